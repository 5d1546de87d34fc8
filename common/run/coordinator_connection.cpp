#include "common/run/coordinator_connection.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <zmq_addon.hpp>

#include <cstring>

#include "common/core/error.hpp"
#include "common/net/mdp.hpp"

namespace travel {

CoordinatorConnection::CoordinatorConnection(const std::string& endpoint, std::chrono::milliseconds send_timeout,
                                             const net::CurveSecurity& security)
    : endpoint_(endpoint), send_timeout_(send_timeout), security_(security), socket_(context_, zmq::socket_type::dealer),
      monitor_(context_, zmq::socket_type::pair) {
  socket_.set(zmq::sockopt::linger, 0);
  net::secure_client_socket(socket_, security, endpoint, "travel submit");
  socket_.set(zmq::sockopt::sndtimeo, static_cast<int>(send_timeout.count()));
  socket_.set(zmq::sockopt::maxmsgsize, net::mdp::kDefaultMaxMessageSize);  // the coordinator's own limit
  socket_.set(zmq::sockopt::heartbeat_ivl, 1000);
  socket_.set(zmq::sockopt::heartbeat_timeout, 5000);
  const std::string monitor_endpoint = fmt::format("inproc://travel-submit-monitor-{}", static_cast<void*>(this));
  if (zmq_socket_monitor(socket_.handle(), monitor_endpoint.c_str(),
                         ZMQ_EVENT_CONNECTED | ZMQ_EVENT_DISCONNECTED | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                             ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) != 0)
    throw Error(std::string("cannot monitor the connection to the coordinator: ") + zmq_strerror(zmq_errno()));
  monitor_.connect(monitor_endpoint);
  try {
    socket_.connect(endpoint);
  } catch (const zmq::error_t& e) {
    throw Error("cannot connect to the coordinator at '" + endpoint + "': " + e.what() +
                " (an endpoint looks like tcp://HOST:PORT or ipc:///PATH)");
  }
}

void CoordinatorConnection::send(const v1::ClientMessage& message) {
  const std::string body = message.SerializeAsString();
  bool sent = false;
  try {
    sent = socket_.send(zmq::buffer(body), zmq::send_flags::none).has_value();
  } catch (const zmq::error_t& e) {
    throw Error("sending to the coordinator at " + endpoint_ + " failed: " + e.what());
  }
  if (!sent)
    throw Error(fmt::format("the coordinator at {} accepted nothing for {} s: is it running (travel-launch prints "
                            "'ready coordinator=ENDPOINT'), and is the endpoint right?",
                            endpoint_, std::chrono::duration<double>(send_timeout_).count()));
}

std::optional<CoordinatorConnection::Event> CoordinatorConnection::next(Clock::time_point deadline) {
  while (true) {
    zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0},
                               {monitor_.handle(), 0, ZMQ_POLLIN, 0},
                               {nullptr, wakeup_.read_fd(), ZMQ_POLLIN, 0}};
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return std::nullopt;
    try {
      zmq::poll(items, 3, left);
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) continue;
      throw;
    }
    if (items[2].revents & ZMQ_POLLIN) {
      wakeup_.drain();
      return std::nullopt;
    }
    if (items[1].revents & ZMQ_POLLIN) {
      if (connection_changed()) return Event{std::nullopt, true, disconnected_at_};
      continue;
    }
    if (!(items[0].revents & ZMQ_POLLIN)) continue;
    std::vector<zmq::message_t> frames;
    if (!zmq::recv_multipart(socket_, std::back_inserter(frames), zmq::recv_flags::dontwait)) continue;
    v1::CoordinatorMessage message;
    if (frames.size() != 1 || !message.ParseFromArray(frames[0].data(), static_cast<int>(frames[0].size()))) {
      spdlog::warn("coordinator at {} sent a message of {} frame(s) that is no travel.v1.CoordinatorMessage: ignored",
                   endpoint_, frames.size());
      continue;
    }
    return Event{std::move(message), false, {}};
  }
}

// Reads one monitor event; true on a connect that follows a disconnect.
bool CoordinatorConnection::connection_changed() {
  std::vector<zmq::message_t> frames;
  if (!zmq::recv_multipart(monitor_, std::back_inserter(frames), zmq::recv_flags::dontwait) || frames.empty() ||
      frames[0].size() < sizeof(uint16_t))
    return false;
  uint16_t event = 0;
  std::memcpy(&event, frames[0].data(), sizeof event);
  uint32_t value = 0;
  if (frames[0].size() >= sizeof event + sizeof value) std::memcpy(&value, frames[0].data<char>() + sizeof event, sizeof value);
  if (event == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) {
    throw Error(fmt::format("the coordinator at {} refused this client's CURVE key {} (status {}): is that public key "
                            "on the coordinator's services.security.allow_list?",
                            endpoint_, security_.keys ? security_.keys->public_key : std::string("(none)"), value));
  }
  if (event == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL && value == ZMQ_PROTOCOL_ERROR_ZMTP_MECHANISM_MISMATCH) {
    throw Error(fmt::format(
        "the coordinator at {} uses another security mechanism than this client ({}): give both or neither "
        "services.security (--secret-key and --server-public-key for a CURVE coordinator)",
        endpoint_, security_.enabled() ? "CURVE" : "plain, without keys"));
  }
  if (event == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL) {
    spdlog::warn("handshake with the coordinator at {} failed (ZMTP protocol error {:#x}); retrying", endpoint_, value);
    return false;
  }
  if (event == ZMQ_EVENT_DISCONNECTED) {
    if (!disconnected_) {
      spdlog::warn("lost the coordinator at {}; waiting for it to come back", endpoint_);
      disconnected_at_ = Clock::now();
    }
    disconnected_ = true;
    return false;
  }
  if (event == ZMQ_EVENT_CONNECTED && disconnected_) {
    disconnected_ = false;
    return true;
  }
  return false;
}

}  // namespace travel
