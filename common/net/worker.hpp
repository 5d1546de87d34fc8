#pragma once
// A Majordomo worker: serves one service through the broker, `concurrency` requests (or, with
// max_batch above 1, batches of requests) at a time, each answered when it is done. Handlers run
// on long-lived threads of the worker's (common/net/job_thread.hpp), one per concurrent job, so
// that heartbeats keep flowing while they work; when the broker goes silent the worker reconnects
// and registers again, so a broker restart is survived.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <zmq.hpp>

#include "common/net/curve.hpp"
#include "common/net/mdp.hpp"
#include "travel/v1/envelope.pb.h"

namespace travel::net {

// Takes a request body, returns the reply body (both serialized protobuf, opaque here). Throwing
// ServiceError fails the request with its code; any other exception fails it with INTERNAL.
using RequestHandler = std::function<std::string(std::string_view request_body)>;

// What became of one request: a reply body, or the status it failed with.
struct HandlerOutcome {
  std::optional<travel::v1::Status> failure;
  std::string reply;
};

// Handles a batch at once (e.g. to make a whole batch durable with one disk sync): one outcome
// per body, in order. Throwing fails every request of the batch with INTERNAL.
using BatchHandler = std::function<std::vector<HandlerOutcome>(const std::vector<std::string_view>& request_bodies)>;

// Runs a RequestHandler on one body, turning what it throws into the outcome's failure.
HandlerOutcome handle_one(const RequestHandler& handler, std::string_view body, const std::string& service);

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
  // The most requests the broker may hand over in one message (READY says it); 1: no batches.
  std::size_t max_batch = 1;
  // Messages (requests or batches) handled at once, on as many threads; the handler must then be
  // safe to call from several threads.
  std::size_t concurrency = 1;
  // When set, heartbeats carry this count, which must grow while the handlers get anywhere (a
  // model answered, a retry waited out); the broker gives what a worker holds to another worker
  // when the count stands still for its stall timeout. Unset: the worker is judged by its
  // heartbeats alone.
  std::function<std::uint64_t()> progress{};
};

struct WorkerCounters {
  std::uint64_t requests_served = 0;  // replies sent, errors included
  std::uint64_t handler_failures = 0;
  std::uint64_t reconnects = 0;
};

class Worker {
 public:
  Worker(zmq::context_t& context, WorkerOptions options, RequestHandler handler);
  Worker(zmq::context_t& context, WorkerOptions options, BatchHandler handler);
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
