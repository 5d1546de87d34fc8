#include "common/net/broker.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <deque>
#include <optional>
#include <unordered_map>
#include <utility>

#include <spdlog/spdlog.h>

#include "common/core/error.hpp"
#include "common/net/frames.hpp"
#include "common/net/status.hpp"
#include "common/net/wakeup_pipe.hpp"
#include "common/net/zap_authenticator.hpp"

namespace travel::net {
namespace {

using mdp::Clock;
using mdp::ClientCommand;
using mdp::WorkerCommand;

struct QueuedRequest {
  std::string client;
  std::string request_id;
  zmq::message_t body;
  std::optional<Clock::time_point> deadline;
};

struct WorkerRecord {
  std::string service;
  Clock::time_point expiry;
  bool idle = true;
  std::size_t batch = 1;  // most requests it takes at once (its READY said)
};

struct ServiceRecord {
  std::deque<std::string> idle_workers;  // least recently used first
  std::deque<QueuedRequest> queue;
  std::size_t workers = 0;
};

std::optional<std::uint64_t> parse_decimal(std::string_view text) {
  std::uint64_t value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

}  // namespace

class Broker::Impl {
 public:
  Impl(zmq::context_t& context, BrokerOptions options)
      : options_(std::move(options)), socket_(context, zmq::socket_type::router) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.set(zmq::sockopt::maxmsgsize, options_.max_message_size);
    socket_.set(zmq::sockopt::router_mandatory, true);
    secure_server_socket(socket_, options_.security, options_.endpoint, "broker");
    if (options_.security.enabled()) zap_.emplace(context, options_.security.allow_list, "broker");
    try {
      socket_.bind(options_.endpoint);
    } catch (const zmq::error_t& error) {
      throw travel::Error("broker could not bind " + options_.endpoint + ": " + error.what() +
                          " (is the address valid and not used by another process?)");
    }
    endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
  }

  const std::string& endpoint() const { return endpoint_; }

  void stop() noexcept {
    stop_requested_.store(true);
    wakeup_.notify();
  }

  BrokerCounters counters() const {
    BrokerCounters snapshot;
    snapshot.requests_received = requests_received_.load();
    snapshot.requests_dispatched = requests_dispatched_.load();
    snapshot.requests_rejected = requests_rejected_.load();
    snapshot.replies_forwarded = replies_forwarded_.load();
    snapshot.malformed_messages = malformed_messages_.load();
    snapshot.workers_expired = workers_expired_.load();
    return snapshot;
  }

  void run() {
    spdlog::info("broker: listening on {} (heartbeat {} ms, liveness {})", endpoint_,
                 options_.heartbeat.interval.count(), options_.heartbeat.liveness);
    next_heartbeat_ = Clock::now() + options_.heartbeat.interval;
    while (!stop_requested_.load()) {
      zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0},
                                 {nullptr, wakeup_.read_fd(), ZMQ_POLLIN, 0}};
      try {
        zmq::poll(items, 2, mdp::poll_timeout_until(next_timed_event(), Clock::now()));
      } catch (const zmq::error_t& error) {
        if (error.num() == EINTR) continue;
        if (error.num() == ETERM) {
          spdlog::info("broker: context shut down; stopped");
          return;
        }
        throw;
      }
      if (items[1].revents & ZMQ_POLLIN) wakeup_.drain();
      if (items[0].revents & ZMQ_POLLIN) receive_pending_messages();
      auto now = Clock::now();
      purge_expired_workers(now);
      reject_expired_requests(now);
      if (now >= next_heartbeat_) {
        send_heartbeats();
        next_heartbeat_ = now + options_.heartbeat.interval;
      }
    }
    disconnect_all_workers();
    spdlog::info("broker: stopped");
  }

 private:
  // Bounded so that timers are still serviced under a flood.
  static constexpr int kMaxMessagesPerWakeup = 1000;

  Clock::time_point next_timed_event() const {
    auto next = next_heartbeat_;
    for (const auto& [name, service] : services_) {
      for (const auto& request : service.queue) {
        if (request.deadline) next = std::min(next, *request.deadline);
      }
    }
    return next;
  }

  void receive_pending_messages() {
    for (int i = 0; i < kMaxMessagesPerWakeup; ++i) {
      std::optional<Frames> frames;
      try {
        frames = try_receive(socket_);
      } catch (const zmq::error_t& error) {
        spdlog::warn("broker: receive failed: {}", error.what());
        return;
      }
      if (!frames) return;
      handle_message(std::move(*frames));
    }
  }

  void malformed(std::string_view peer, std::string_view reason) {
    ++malformed_messages_;
    spdlog::warn("broker: malformed message from peer {}: {}", printable(peer), reason);
  }

  void handle_message(Frames frames) {
    std::string peer = frames.empty() ? std::string{} : std::string(frame_view(frames[0]));
    if (frames.size() < 4) {
      return malformed(peer, "too few frames (" + std::to_string(frames.size()) + ")");
    }
    if (frames[1].size() != 0) return malformed(peer, "missing empty delimiter frame");
    auto header = frame_view(frames[2]);
    if (header == mdp::kClientHeader) return handle_client(peer, frames);
    if (header == mdp::kWorkerHeader) return handle_worker(peer, frames);
    malformed(peer, "unknown protocol header '" + printable(header.substr(0, 16)) + "'");
  }

  // ---- clients ----

  void handle_client(const std::string& client, Frames& frames) {
    auto command = command_byte(frames[3]);
    const bool batch = command == static_cast<std::uint8_t>(ClientCommand::kRequests);
    if (!batch && command != static_cast<std::uint8_t>(ClientCommand::kRequest)) {
      return malformed(client, "client command is not REQUEST or REQUESTS");
    }
    const std::size_t count = frames.size() - 1;
    if (!batch && count != mdp::kClientRequestFrames) {
      return malformed(client, "client REQUEST has " + std::to_string(count) + " frames, expected " +
                                   std::to_string(mdp::kClientRequestFrames));
    }
    if (batch && (count < mdp::kClientRequestsHeadFrames + mdp::kClientRequestsItemFrames ||
                  (count - mdp::kClientRequestsHeadFrames) % mdp::kClientRequestsItemFrames != 0)) {
      return malformed(client, "client REQUESTS has " + std::to_string(count) +
                                   " frames, expected 5 + 2 per request");
    }
    // REQUEST: service | request-id | ttl | body; REQUESTS: service | ttl | (request-id | body) x N.
    std::string service(frame_view(frames[4]));
    auto ttl_ms = parse_decimal(frame_view(frames[batch ? 5 : 6]));
    if (service.empty()) return malformed(client, "client REQUEST names no service");
    if (!ttl_ms) return malformed(client, "client REQUEST time-to-live is not a decimal number");
    if (batch) {
      for (std::size_t i = 6; i < frames.size(); i += mdp::kClientRequestsItemFrames)
        enqueue(client, service, std::string(frame_view(frames[i])), std::move(frames[i + 1]), *ttl_ms);
    } else {
      enqueue(client, service, std::string(frame_view(frames[5])), std::move(frames[7]), *ttl_ms);
    }
    if (service != mdp::kServiceDiscovery) dispatch(service);
  }

  void enqueue(const std::string& client, const std::string& service, std::string request_id, zmq::message_t body,
               std::uint64_t ttl_ms) {
    ++requests_received_;
    if (service == mdp::kServiceDiscovery) return answer_service_discovery(client, request_id, frame_view(body));
    auto& record = services_[service];
    if (record.queue.size() >= options_.max_queued_requests) {
      return reject(client, service, request_id, travel::v1::STATUS_CODE_RESOURCE_EXHAUSTED,
                    "queue for service '" + printable(service) + "' is full (" +
                        std::to_string(record.queue.size()) + " requests waiting for a worker)");
    }
    QueuedRequest request{client, std::move(request_id), std::move(body), std::nullopt};
    if (ttl_ms > 0) request.deadline = Clock::now() + std::chrono::milliseconds(ttl_ms);
    record.queue.push_back(std::move(request));
  }

  void answer_service_discovery(const std::string& client, const std::string& request_id,
                                std::string_view asked_service) {
    auto found = services_.find(std::string(asked_service));
    bool known = found != services_.end() && found->second.workers > 0;
    send_to_client(client, ClientCommand::kReply, mdp::kServiceDiscovery, request_id,
                   make_frame(known ? "200" : "404"));
  }

  void reject(const std::string& client, std::string_view service, std::string_view request_id,
              travel::v1::StatusCode code, const std::string& message) {
    ++requests_rejected_;
    spdlog::warn("broker: rejected request {} of client {} for '{}': {}", printable(request_id),
                 printable(client), service, message);
    send_to_client(client, ClientCommand::kError, service, request_id,
                   make_frame(make_status(code, message).SerializeAsString()));
  }

  void send_to_client(const std::string& client, ClientCommand command, std::string_view service,
                      std::string_view request_id, zmq::message_t body) {
    Frames frames;
    frames.reserve(1 + mdp::kClientReplyFrames);
    frames.push_back(make_frame(client));
    frames.push_back(make_frame(""));
    frames.push_back(make_frame(mdp::kClientHeader));
    frames.push_back(make_command_frame(static_cast<std::uint8_t>(command)));
    frames.push_back(make_frame(service));
    frames.push_back(make_frame(request_id));
    frames.push_back(std::move(body));
    if (!try_send(socket_, frames)) {
      spdlog::debug("broker: client {} is gone; dropped {} for request {}", printable(client),
                    mdp::to_string(command), printable(request_id));
    }
  }

  // ---- workers ----

  void handle_worker(const std::string& identity, Frames& frames) {
    auto byte = command_byte(frames[3]);
    if (!byte) return malformed(identity, "worker command frame is not one byte");
    auto command = static_cast<WorkerCommand>(*byte);
    auto known = workers_.find(identity);
    if (known != workers_.end()) known->second.expiry = Clock::now() + options_.heartbeat.expiry();
    std::size_t frame_count = frames.size() - 1;

    switch (command) {
      case WorkerCommand::kReady: {
        if (frame_count != mdp::kWorkerReadyFrames && frame_count != mdp::kWorkerReadyFrames + 1) {
          return malformed(identity, "worker READY has " + std::to_string(frame_count) + " frames");
        }
        std::string service(frame_view(frames[4]));
        if (service.empty() || service.starts_with("mmi.")) {
          malformed(identity, "worker READY names no usable service '" + service + "'");
          send_to_worker(identity, WorkerCommand::kDisconnect);
          return;
        }
        std::size_t batch = 1;
        if (frame_count == mdp::kWorkerReadyFrames + 1) {
          const auto asked = parse_decimal(frame_view(frames[5]));
          if (!asked || *asked == 0) {
            malformed(identity, "worker READY batch '" + printable(frame_view(frames[5])) + "' is not a positive number");
            send_to_worker(identity, WorkerCommand::kDisconnect);
            return;
          }
          batch = static_cast<std::size_t>(std::min<std::uint64_t>(*asked, mdp::kMaxBatch));
        }
        if (known != workers_.end()) {
          malformed(identity, "READY from an already registered worker");
          remove_worker(identity);
          send_to_worker(identity, WorkerCommand::kDisconnect);
          return;
        }
        register_worker(identity, service, batch);
        return dispatch(service);
      }
      case WorkerCommand::kReply:
      case WorkerCommand::kError: {
        if (frame_count != mdp::kWorkerReplyFrames) {
          return malformed(identity, "worker " + std::string(mdp::to_string(command)) + " has " +
                                         std::to_string(frame_count) + " frames");
        }
        if (!registered(identity, known)) return;
        auto client_command =
            command == WorkerCommand::kReply ? ClientCommand::kReply : ClientCommand::kError;
        std::string service = known->second.service;
        send_to_client(std::string(frame_view(frames[4])), client_command, service,
                       frame_view(frames[5]), std::move(frames[6]));
        ++replies_forwarded_;
        mark_idle(identity, known->second);
        return dispatch(service);
      }
      case WorkerCommand::kReplies: {
        if (frame_count < 3 + mdp::kWorkerRepliesItemFrames || (frame_count - 3) % mdp::kWorkerRepliesItemFrames != 0) {
          return malformed(identity, "worker REPLIES has " + std::to_string(frame_count) + " frames, expected 3 + 4 per reply");
        }
        if (!registered(identity, known)) return;
        std::string service = known->second.service;
        forward_replies(identity, service, frames);
        mark_idle(identity, known->second);
        return dispatch(service);
      }
      case WorkerCommand::kHeartbeat:
        if (frame_count != mdp::kWorkerSignalFrames) {
          return malformed(identity, "worker HEARTBEAT has " + std::to_string(frame_count) +
                                         " frames");
        }
        if (known == workers_.end()) {
          spdlog::info("broker: heartbeat from unregistered worker {}; telling it to reconnect",
                       printable(identity));
          send_to_worker(identity, WorkerCommand::kDisconnect);
        }
        return;
      case WorkerCommand::kDisconnect:
        if (known != workers_.end()) {
          spdlog::info("broker: worker {} of '{}' disconnected", printable(identity),
                       known->second.service);
          remove_worker(identity);
        }
        return;
      case WorkerCommand::kRequest:
      case WorkerCommand::kRequests:
        return malformed(identity, "worker sent REQUEST, which only the broker sends");
    }
    malformed(identity, "unknown worker command " + printable(frame_view(frames[3])));
  }

  // False (and the worker told to reconnect) for a reply from a worker the broker does not know.
  bool registered(const std::string& identity, std::unordered_map<std::string, WorkerRecord>::iterator known) {
    if (known != workers_.end()) return true;
    spdlog::warn("broker: reply from unregistered worker {}; telling it to reconnect", printable(identity));
    send_to_worker(identity, WorkerCommand::kDisconnect);
    return false;
  }

  // A worker's REPLIES, one REPLIES per client they are for (frames: 0x08 then 4 per reply).
  void forward_replies(const std::string& identity, const std::string& service, Frames& frames) {
    std::unordered_map<std::string, Frames> by_client;
    for (std::size_t i = 4; i + 3 < frames.size(); i += mdp::kWorkerRepliesItemFrames) {
      const auto worker_command = command_byte(frames[i]);
      const bool ok = worker_command == static_cast<std::uint8_t>(WorkerCommand::kReply);
      if (!ok && worker_command != static_cast<std::uint8_t>(WorkerCommand::kError)) {
        malformed(identity, "REPLIES item command is neither REPLY nor ERROR");
        continue;
      }
      auto& out = by_client[std::string(frame_view(frames[i + 1]))];
      out.push_back(make_command_frame(static_cast<std::uint8_t>(ok ? ClientCommand::kReply : ClientCommand::kError)));
      out.push_back(std::move(frames[i + 2]));
      out.push_back(std::move(frames[i + 3]));
      ++replies_forwarded_;
    }
    for (auto& [client, items] : by_client) {
      Frames message;
      message.reserve(mdp::kClientRepliesHeadFrames + 1 + items.size());
      message.push_back(make_frame(client));
      message.push_back(make_frame(""));
      message.push_back(make_frame(mdp::kClientHeader));
      message.push_back(make_command_frame(static_cast<std::uint8_t>(ClientCommand::kReplies)));
      message.push_back(make_frame(service));
      for (auto& frame : items) message.push_back(std::move(frame));
      if (!try_send(socket_, message))
        spdlog::debug("broker: client {} is gone; dropped {} replies", printable(client), items.size() / 3);
    }
  }

  void register_worker(const std::string& identity, const std::string& service, std::size_t batch) {
    workers_[identity] = WorkerRecord{service, Clock::now() + options_.heartbeat.expiry(), true, batch};
    auto& record = services_[service];
    ++record.workers;
    record.idle_workers.push_back(identity);
    spdlog::info("broker: worker {} ready for '{}' ({} registered, batches of up to {})", printable(identity), service,
                 record.workers, batch);
  }

  void mark_idle(const std::string& identity, WorkerRecord& worker) {
    if (worker.idle) return;
    worker.idle = true;
    services_[worker.service].idle_workers.push_back(identity);
  }

  void remove_worker(const std::string& identity) {
    auto found = workers_.find(identity);
    if (found == workers_.end()) return;
    auto& record = services_[found->second.service];
    std::erase(record.idle_workers, identity);
    --record.workers;
    workers_.erase(found);
  }

  bool send_to_worker(const std::string& identity, WorkerCommand command, Frames extra = {}) {
    Frames frames;
    frames.reserve(4 + extra.size());
    frames.push_back(make_frame(identity));
    frames.push_back(make_frame(""));
    frames.push_back(make_frame(mdp::kWorkerHeader));
    frames.push_back(make_command_frame(static_cast<std::uint8_t>(command)));
    for (auto& frame : extra) frames.push_back(std::move(frame));
    return try_send(socket_, frames);
  }

  // Each idle worker (least recently used first) takes its share of the queue: one request, or
  // for a worker that takes batches up to ceil(queued / workers of the service), so that a busy
  // worker's share is left for it or for the next worker to become idle.
  void dispatch(const std::string& service) {
    auto& record = services_[service];
    auto now = Clock::now();
    const std::size_t workers = std::max<std::size_t>(record.workers, 1);
    const std::size_t share = (record.queue.size() + workers - 1) / workers;
    while (!record.idle_workers.empty() && !record.queue.empty()) {
      std::string identity = record.idle_workers.front();
      const std::size_t want = std::max<std::size_t>(1, std::min(workers_[identity].batch, share));
      std::vector<QueuedRequest> batch;
      while (batch.size() < want && !record.queue.empty()) {
        QueuedRequest request = std::move(record.queue.front());
        record.queue.pop_front();
        if (request.deadline && *request.deadline <= now) {
          reject_expired(service, request);
          continue;
        }
        batch.push_back(std::move(request));
      }
      if (batch.empty()) continue;
      record.idle_workers.pop_front();
      Frames payload;
      payload.reserve(batch.size() * mdp::kWorkerRequestsItemFrames);
      for (const auto& request : batch) {
        payload.push_back(make_frame(request.client));
        payload.push_back(make_frame(request.request_id));
        payload.push_back(zmq::message_t(request.body.data(), request.body.size()));
      }
      const auto command = batch.size() == 1 ? WorkerCommand::kRequest : WorkerCommand::kRequests;
      if (!send_to_worker(identity, command, std::move(payload))) {
        spdlog::warn("broker: worker {} of '{}' unreachable; dropped", printable(identity), service);
        remove_worker(identity);
        for (auto it = batch.rbegin(); it != batch.rend(); ++it) record.queue.push_front(std::move(*it));
        continue;
      }
      workers_[identity].idle = false;
      requests_dispatched_ += batch.size();
    }
  }

  void reject_expired(const std::string& service, const QueuedRequest& request) {
    reject(request.client, service, request.request_id, travel::v1::STATUS_CODE_DEADLINE_EXCEEDED,
           "no worker of service '" + printable(service) + "' took the request before its deadline");
  }

  void reject_expired_requests(Clock::time_point now) {
    for (auto& [service, record] : services_) {
      auto expired = [&](const QueuedRequest& request) {
        return request.deadline && *request.deadline <= now;
      };
      for (const auto& request : record.queue) {
        if (expired(request)) reject_expired(service, request);
      }
      std::erase_if(record.queue, expired);
    }
  }

  void purge_expired_workers(Clock::time_point now) {
    std::vector<std::string> expired;
    for (const auto& [identity, worker] : workers_) {
      if (worker.expiry <= now) expired.push_back(identity);
    }
    for (const auto& identity : expired) {
      spdlog::warn("broker: worker {} of '{}' silent for {} ms; dropped", printable(identity),
                   workers_[identity].service, options_.heartbeat.expiry().count());
      ++workers_expired_;
      remove_worker(identity);
    }
  }

  void send_heartbeats() {
    std::vector<std::string> unreachable;
    for (const auto& [identity, worker] : workers_) {
      if (!send_to_worker(identity, WorkerCommand::kHeartbeat)) unreachable.push_back(identity);
    }
    for (const auto& identity : unreachable) {
      spdlog::warn("broker: worker {} of '{}' unreachable; dropped", printable(identity),
                   workers_[identity].service);
      remove_worker(identity);
    }
  }

  void disconnect_all_workers() {
    for (const auto& [identity, worker] : workers_) {
      send_to_worker(identity, WorkerCommand::kDisconnect);
    }
    workers_.clear();
  }

  BrokerOptions options_;
  std::optional<ZapAuthenticator> zap_;  // declared first: it outlives the socket it authenticates
  zmq::socket_t socket_;
  std::string endpoint_;
  WakeupPipe wakeup_;
  std::atomic<bool> stop_requested_{false};
  std::unordered_map<std::string, WorkerRecord> workers_;
  std::unordered_map<std::string, ServiceRecord> services_;
  Clock::time_point next_heartbeat_{};

  std::atomic<std::uint64_t> requests_received_{0};
  std::atomic<std::uint64_t> requests_dispatched_{0};
  std::atomic<std::uint64_t> requests_rejected_{0};
  std::atomic<std::uint64_t> replies_forwarded_{0};
  std::atomic<std::uint64_t> malformed_messages_{0};
  std::atomic<std::uint64_t> workers_expired_{0};
};

Broker::Broker(zmq::context_t& context, BrokerOptions options)
    : impl_(std::make_unique<Impl>(context, std::move(options))) {}

Broker::~Broker() = default;

const std::string& Broker::endpoint() const { return impl_->endpoint(); }

void Broker::run() { impl_->run(); }

void Broker::stop() noexcept { impl_->stop(); }

BrokerCounters Broker::counters() const { return impl_->counters(); }

}  // namespace travel::net
