#pragma once
// The Majordomo broker: one ROUTER socket, bound to one endpoint that clients and workers share
// (the header frame tells them apart; see mdp.hpp). Workers register per service and heartbeat;
// requests queue per service until a worker has room and go to the least recently used one. The
// broker keeps what each worker holds and hands it to another worker when that one dies or stalls.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include <zmq.hpp>

#include "common/net/curve.hpp"
#include "common/net/mdp.hpp"

namespace travel::net {

struct BrokerOptions {
  // "tcp://127.0.0.1:*" binds an ephemeral port; endpoint() then tells which.
  std::string endpoint = "tcp://127.0.0.1:5555";
  mdp::Heartbeat heartbeat;
  // Requests waiting for a worker, per service; one more is refused with RESOURCE_EXHAUSTED.
  std::size_t max_queued_requests = 1024;
  // A worker that reports progress in its heartbeats and holds requests without it moving (nor
  // answering) for this long is stalled: what it holds goes to another worker.
  std::chrono::milliseconds stall_timeout{10000};
  // Requests of a service with no registered worker fail with UNAVAILABLE after this long.
  std::chrono::milliseconds unserved_timeout{30000};
  // A request whose worker was lost (died, stalled) this many times fails with UNAVAILABLE the
  // next time instead of being handed out again: a request that kills its workers.
  int max_redeliveries = 3;
  // ZMQ_MAXMSGSIZE: a peer that sends a bigger frame is disconnected by ZeroMQ.
  std::int64_t max_message_size = mdp::kDefaultMaxMessageSize;
  // CURVE server with a ZAP handler on this context when enabled; plain (loopback only) otherwise.
  CurveSecurity security{};
};

struct BrokerCounters {
  std::uint64_t requests_received = 0;
  std::uint64_t requests_dispatched = 0;
  std::uint64_t requests_rejected = 0;  // queue full, deadline passed, unserved or lost too often
  std::uint64_t requests_redelivered = 0;  // handed out again after their worker was lost
  std::uint64_t duplicates_dropped = 0;    // sent again while a worker held them
  std::uint64_t replies_forwarded = 0;
  std::uint64_t malformed_messages = 0;
  std::uint64_t workers_expired = 0;
  std::uint64_t workers_stalled = 0;
};

class Broker {
 public:
  // Binds at once; throws travel::Error when the endpoint cannot be bound.
  Broker(zmq::context_t& context, BrokerOptions options);
  ~Broker();
  Broker(const Broker&) = delete;
  Broker& operator=(const Broker&) = delete;

  // The bound endpoint with any wildcard port resolved, e.g. "tcp://127.0.0.1:40123".
  [[nodiscard]] const std::string& endpoint() const;

  // Routes messages until stop() is called. Call from one thread only.
  void run();

  // Thread-safe and async-signal-safe: run() returns soon after.
  void stop() noexcept;

  // A snapshot; safe to call from any thread while run() is going.
  [[nodiscard]] BrokerCounters counters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace travel::net
