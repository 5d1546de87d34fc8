#pragma once
// A Majordomo worker: serves one service through the broker, one request at a time. The handler
// runs on its own thread so that heartbeats keep flowing while it works; when the broker goes
// silent the worker reconnects and registers again, so a broker restart is survived.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include <zmq.hpp>

#include "common/net/curve.hpp"
#include "common/net/mdp.hpp"

namespace travel::net {

// Takes a request body, returns the reply body (both serialized protobuf, opaque here). Throwing
// ServiceError fails the request with its code; any other exception fails it with INTERNAL.
using RequestHandler = std::function<std::string(std::string_view request_body)>;

struct WorkerOptions {
  std::string broker_endpoint;
  std::string service;
  mdp::Heartbeat heartbeat;
  // Pause between losing the broker and connecting again.
  std::chrono::milliseconds reconnect_delay{250};
  // Replies bigger than this are replaced by a RESOURCE_EXHAUSTED error (the broker would
  // otherwise drop the connection); keep it equal to the broker's limit.
  std::int64_t max_message_size = mdp::kDefaultMaxMessageSize;
  CurveSecurity security{};  // this worker's key pair and the broker's public key, or plain
};

struct WorkerCounters {
  std::uint64_t requests_served = 0;  // replies sent, errors included
  std::uint64_t handler_failures = 0;
  std::uint64_t reconnects = 0;
};

class Worker {
 public:
  Worker(zmq::context_t& context, WorkerOptions options, RequestHandler handler);
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // Serves until stop() is called (or the context is shut down). A handler still running then is
  // waited for; its reply is sent if the broker is still there.
  void run();

  // Thread-safe and async-signal-safe.
  void stop() noexcept;

  [[nodiscard]] WorkerCounters counters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace travel::net
