#pragma once
// A real HTTP server on 127.0.0.1 (an ephemeral port) playing an OpenAI-compatible model
// server for the model backends' tests: each test installs how it answers
// /v1/chat/completions and /v1/embeddings, and reads how many requests arrived and how many
// were in flight at once. Fault mode: for a while every request is answered with an HTTP error
// (fail_for) or held before it is answered (hang_for), then the server recovers by itself.
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace travel::testing {

class StandInModelServer {
 public:
  using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;

  // port 0: an ephemeral one; another: that one (a server started again where one was).
  explicit StandInModelServer(int port = 0) {
    // Held requests (hang_for) must not queue the others behind them: a thread each.
    server_.new_task_queue = [] { return new httplib::ThreadPool(64); };
    // As a model server does: a connection serves request after request (httplib closes after 5),
    // and a reply is not held back waiting for the ACK of its headers (Nagle).
    server_.set_keep_alive_max_count(100000);
    server_.set_tcp_nodelay(true);
    server_.Post("/v1/chat/completions", [this](const httplib::Request& q, httplib::Response& r) { serve(chat_, q, r); });
    server_.Post("/v1/embeddings", [this](const httplib::Request& q, httplib::Response& r) { serve(embeddings_, q, r); });
    port_ = port == 0 ? server_.bind_to_any_port("127.0.0.1") : (server_.bind_to_port("127.0.0.1", port) ? port : -1);
    if (port_ <= 0) throw std::runtime_error("stand-in model server could not bind 127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~StandInModelServer() {
    server_.stop();
    thread_.join();
  }
  StandInModelServer(const StandInModelServer&) = delete;
  StandInModelServer& operator=(const StandInModelServer&) = delete;

  std::string base_url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }
  int port() const { return port_; }
  void on_chat(Handler handler) {
    std::lock_guard lock(mutex_);
    chat_ = std::move(handler);
  }
  void on_embeddings(Handler handler) {
    std::lock_guard lock(mutex_);
    embeddings_ = std::move(handler);
  }

  // Every request that arrives in the next `period` is answered with `status` instead.
  void fail_for(std::chrono::milliseconds period, int status = 500) {
    std::lock_guard lock(mutex_);
    fault_ = Fault{Fault::kError, std::chrono::steady_clock::now() + period, status, {}};
  }
  // Every request that arrives in the next `period` is held for `hang`, then answered as usual
  // (a client whose timeout is shorter has given up on it by then).
  void hang_for(std::chrono::milliseconds period, std::chrono::milliseconds hang) {
    std::lock_guard lock(mutex_);
    fault_ = Fault{Fault::kHang, std::chrono::steady_clock::now() + period, 0, hang};
  }
  // A schedule of faults that starts with the next request to arrive: each phase lasts its
  // period from the end of the one before, then the server answers normally again.
  struct FaultPhase {
    std::chrono::milliseconds period;
    int status = 500;                      // answer with this, or
    std::chrono::milliseconds hang{0};     // with hang > 0: hold each request this long instead
  };
  void faults_from_next_request(std::vector<FaultPhase> phases) {
    std::lock_guard lock(mutex_);
    schedule_ = std::move(phases);
  }
  // Requests answered with an error or held by the fault mode.
  int faulted() const { return faulted_; }

  int requests() const { return requests_; }
  int max_in_flight() const { return max_in_flight_; }
  // TCP connections the requests came on: each has a client port of its own.
  size_t connections() const {
    std::lock_guard lock(mutex_);
    return peers_.size();
  }
  std::vector<nlohmann::json> bodies() const {
    std::lock_guard lock(mutex_);
    return bodies_;
  }
  std::vector<std::string> authorizations() const {
    std::lock_guard lock(mutex_);
    return authorizations_;
  }

  // The body of a successful chat completion answering `content`.
  static std::string chat_reply(const std::string& content, int prompt_tokens = 10, int completion_tokens = 3) {
    return nlohmann::json{{"id", "stand-in"},
                          {"object", "chat.completion"},
                          {"choices", {{{"index", 0}, {"message", {{"role", "assistant"}, {"content", content}}}}}},
                          {"usage", {{"prompt_tokens", prompt_tokens}, {"completion_tokens", completion_tokens}}}}
        .dump();
  }

 private:
  void serve(const Handler& handler, const httplib::Request& request, httplib::Response& response) {
    const int now = ++in_flight_;
    for (int seen = max_in_flight_; now > seen && !max_in_flight_.compare_exchange_weak(seen, now);) {
    }
    ++requests_;
    Handler h;
    Fault fault;
    {
      std::lock_guard lock(mutex_);
      bodies_.push_back(nlohmann::json::parse(request.body, nullptr, false));
      peers_.insert(request.remote_addr + ":" + std::to_string(request.remote_port));
      authorizations_.push_back(request.get_header_value("Authorization"));
      h = handler;
      auto now = std::chrono::steady_clock::now();
      if (!schedule_.empty()) {  // armed: the phases start now
        phases_.clear();
        for (const auto& p : schedule_) {
          now += p.period;
          phases_.push_back(Fault{p.hang.count() > 0 ? Fault::kHang : Fault::kError, now, p.status, p.hang});
        }
        schedule_.clear();
      }
      now = std::chrono::steady_clock::now();
      if (now < fault_.until) fault = fault_;
      for (const auto& p : phases_)
        if (now < p.until) {
          fault = p;
          break;
        }
    }
    if (fault.kind != Fault::kNone) ++faulted_;
    if (fault.kind == Fault::kHang) std::this_thread::sleep_for(fault.hang);
    if (fault.kind == Fault::kError) {
      response.status = fault.status;
      response.set_content(R"({"error": {"message": "stand-in server in fault mode"}})", "application/json");
    } else if (h)
      h(request, response);
    else
      response.status = 404;
    --in_flight_;
  }

  struct Fault {
    enum Kind { kNone, kError, kHang } kind = kNone;
    std::chrono::steady_clock::time_point until{};
    int status = 0;
    std::chrono::milliseconds hang{0};
  };

  httplib::Server server_;
  int port_ = 0;
  Fault fault_;
  std::vector<FaultPhase> schedule_;
  std::vector<Fault> phases_;
  std::atomic<int> faulted_{0};
  std::thread thread_;
  mutable std::mutex mutex_;
  std::set<std::string> peers_;  // "address:port" of every connection seen
  Handler chat_, embeddings_;
  std::atomic<int> requests_{0}, in_flight_{0}, max_in_flight_{0};
  std::vector<nlohmann::json> bodies_;
  std::vector<std::string> authorizations_;
};

}  // namespace travel::testing
