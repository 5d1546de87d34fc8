#include "common/net/zap_authenticator.hpp"

#include <atomic>
#include <chrono>
#include <set>
#include <system_error>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>
#include <zmq_addon.hpp>

#include "common/core/error.hpp"
#include "common/net/curve.hpp"

namespace travel::net {

class ZapAuthenticator::Impl {
 public:
  Impl(zmq::context_t& context, std::filesystem::path allow_list, std::string owner)
      : allow_list_path_(std::move(allow_list)), owner_(std::move(owner)), socket_(context, zmq::socket_type::rep) {
    reload_if_changed(/*initial=*/true);
    socket_.set(zmq::sockopt::linger, 0);
    try {
      socket_.bind("inproc://zeromq.zap.01");
    } catch (const zmq::error_t& error) {
      throw Error(owner_ + ": cannot start the ZAP handler (inproc://zeromq.zap.01): " + error.what());
    }
    spdlog::info("{}: CURVE on; {} public keys allowed ({})", owner_, allowed_.size(), allow_list_path_.string());
    thread_ = std::thread([this] { serve(); });
  }

  ~Impl() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }

 private:
  void serve() {
    while (!stop_.load()) {
      zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
      try {
        if (zmq::poll(&item, 1, std::chrono::milliseconds(100)) == 0) continue;
        std::vector<zmq::message_t> request;
        if (!zmq::recv_multipart(socket_, std::back_inserter(request), zmq::recv_flags::dontwait)) continue;
        answer(request);
      } catch (const zmq::error_t& error) {
        if (error.num() == ETERM) return;
        if (error.num() != EINTR) spdlog::warn("{}: ZAP handler: {}", owner_, error.what());
      }
    }
  }

  void answer(const std::vector<zmq::message_t>& request) {
    // version, request id, domain, address, routing id, mechanism, credentials...
    const std::string request_id = request.size() > 1 ? request[1].to_string() : std::string();
    const std::string address = request.size() > 3 ? request[3].to_string() : std::string("?");
    const std::string mechanism = request.size() > 5 ? request[5].to_string() : std::string("(none: malformed request)");
    std::string user_id;
    bool ok = false;
    std::string why;
    if (mechanism == "NULL") {
      ok = true;
    } else if (mechanism == "CURVE" && request.size() >= 7) {
      const std::string key = z85_encode_key(request[6].to_string_view());
      reload_if_changed(false);
      ok = allowed_.count(key) > 0;
      user_id = key;
      if (!ok) {
        why = "key not allowed";
        spdlog::warn("{}: refused CURVE peer {} with public key {}: not in the allow-list {}", owner_, address, key,
                     allow_list_path_.string());
      }
    } else {
      why = "mechanism " + mechanism + " not accepted";
      spdlog::warn("{}: refused peer {}: {} (only CURVE and, on loopback, NULL)", owner_, address, why);
    }
    std::vector<zmq::const_buffer> reply{zmq::str_buffer("1.0"), zmq::buffer(request_id),
                                         ok ? zmq::str_buffer("200") : zmq::str_buffer("400"),
                                         zmq::buffer(ok ? std::string("OK") : why), zmq::buffer(user_id),
                                         zmq::const_buffer()};
    zmq::send_multipart(socket_, reply);
  }

  void reload_if_changed(bool initial) {
    std::error_code error;
    const auto modified = std::filesystem::last_write_time(allow_list_path_, error);
    if (!initial && (error || modified == modified_)) return;
    try {
      allowed_ = read_curve_allow_list(allow_list_path_);
      modified_ = modified;
      if (!initial) spdlog::info("{}: allow-list {} reread: {} public keys", owner_, allow_list_path_.string(), allowed_.size());
    } catch (const Error& e) {
      if (initial) throw;
      modified_ = modified;
      spdlog::error("{}: {}; keeping the previous {} keys", owner_, e.what(), allowed_.size());
    }
  }

  std::filesystem::path allow_list_path_;
  std::string owner_;
  zmq::socket_t socket_;
  std::set<std::string> allowed_;
  std::filesystem::file_time_type modified_{};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

ZapAuthenticator::ZapAuthenticator(zmq::context_t& context, std::filesystem::path allow_list, std::string owner)
    : impl_(std::make_unique<Impl>(context, std::move(allow_list), std::move(owner))) {}
ZapAuthenticator::~ZapAuthenticator() = default;

}  // namespace travel::net
