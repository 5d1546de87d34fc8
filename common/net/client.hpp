#pragma once
// A Majordomo client with many requests in flight: send() queues a request and returns its id,
// poll() hands back the requests that completed (with a reply or for good with an error).
// The broker owns delivery (mdp.hpp): it redelivers what a lost worker held and every heartbeat
// names the requests it holds. A request the broker has not named for the timeout (the broker
// was restarted, a message was lost) is sent again under the same id, which the broker
// recognises; after max_attempts sends it fails with UNAVAILABLE. The first reply completes the
// request; later or duplicate replies are recognised by id and dropped.
// Requests sent between two polls go out together: one REQUESTS message per service (mdp.hpp),
// which the broker queues as separate requests, so batching changes the message count only.
// Not thread-safe: use one Client per thread.
#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <zmq.hpp>

#include "common/net/curve.hpp"
#include "common/net/frames.hpp"
#include "common/net/mdp.hpp"
#include "travel/v1/envelope.pb.h"

namespace travel::net {

using RequestId = std::uint64_t;

struct RetryPolicy {
  std::chrono::milliseconds timeout{3000};  // without a word from the broker about the request
  int max_attempts = 3;                     // sends before it fails
  // End to end, from send() to the reply, however long it waited; 0: none.
  std::chrono::milliseconds deadline{0};
};

struct ClientOptions {
  std::string broker_endpoint;
  RetryPolicy retry;
  // Bodies bigger than this fail at once with RESOURCE_EXHAUSTED instead of being sent.
  std::int64_t max_message_size = mdp::kDefaultMaxMessageSize;
  CurveSecurity security{};  // this client's key pair and the broker's public key, or plain
};

struct Reply {
  RequestId id = 0;
  std::string service;
  travel::v1::Status status;  // STATUS_CODE_OK when body holds the service's reply
  std::string body;
  int attempts = 0;

  [[nodiscard]] bool ok() const { return status.code() == travel::v1::STATUS_CODE_OK; }
};

class Client {
 public:
  Client(zmq::context_t& context, ClientOptions options);
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  RequestId send(std::string service, std::string body);
  RequestId send(std::string service, std::string body, RetryPolicy policy);

  // Waits up to `timeout` for at least one request to complete and returns all that have.
  // Returns at once, empty, when nothing is in flight.
  std::vector<Reply> poll(std::chrono::milliseconds timeout);

  // Sends one request and waits until it completes. Replies to other requests that arrive
  // meanwhile are kept for the next poll().
  Reply request(std::string service, std::string body);
  Reply request(std::string service, std::string body, RetryPolicy policy);

  // Stops waiting for a request; a reply that still comes is dropped. False when unknown.
  bool cancel(RequestId id);

  [[nodiscard]] std::size_t in_flight() const { return pending_.size(); }

  // For a caller that waits on this client and other sockets in one zmq::poll: the socket
  // replies arrive on (poll it for ZMQ_POLLIN, then call poll(0ms)), and the earliest time an
  // attempt times out (poll(0ms) then retries or fails it); nullopt when nothing is in flight.
  [[nodiscard]] void* socket_handle() { return socket_.handle(); }
  [[nodiscard]] std::optional<mdp::Clock::time_point> next_deadline() const;
  [[nodiscard]] std::uint64_t late_replies_dropped() const { return late_replies_dropped_; }

 private:
  struct Pending {
    std::string service;
    std::string body;
    RetryPolicy policy;
    int attempt = 0;
    mdp::Clock::time_point attempt_deadline{};  // the broker's last word about it + timeout
    std::optional<mdp::Clock::time_point> deadline{};  // end to end
  };

  // Starts an attempt: the request waits in the outbox for the next flush().
  void transmit(RequestId id, Pending& pending);
  // Sends what the outbox holds, a REQUESTS message per service and time-out (or a plain
  // REQUEST for one).
  void flush();
  void send_batch(const std::string& service, std::chrono::milliseconds ttl, const std::vector<RequestId>& ids);
  void handle_answer(std::uint8_t command, std::string_view wire_request_id, const zmq::message_t& body);
  void handle_heartbeat(const Frames& frames);
  // Receives, retries and fails until something completes or `until` passes.
  void pump(mdp::Clock::time_point until);
  void receive_pending_messages();
  void handle_message(Frames& frames);
  void retry_or_fail(RequestId id, Pending& pending, mdp::Clock::time_point now);
  void retry_or_fail_expired(mdp::Clock::time_point now);
  void complete(RequestId id, Pending& pending, travel::v1::Status status, std::string body);

  ClientOptions options_;
  zmq::socket_t socket_;
  RequestId next_id_ = 1;
  std::map<RequestId, Pending> pending_;
  std::vector<RequestId> outbox_;  // attempts started but not sent yet, in order
  std::vector<Reply> completed_;
  std::uint64_t late_replies_dropped_ = 0;
};

}  // namespace travel::net
