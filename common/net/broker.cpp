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
  Clock::time_point enqueued;
  int redeliveries = 0;
  bool answered = false;  // held past its deadline: the client was told; the worker's reply is dropped
};

// One REQUEST or REQUESTS message a worker holds, with what it carried (kept for redelivery).
using HeldJob = std::vector<QueuedRequest>;

struct WorkerRecord {
  std::string service;
  Clock::time_point expiry;
  std::size_t batch = 1;        // most requests it takes in one message (its READY said)
  std::size_t concurrency = 1;  // messages it holds at once
  std::vector<HeldJob> jobs;
  bool listed = true;           // in its service's available_workers
  bool reports_progress = false;
  std::uint64_t progress = 0;
  Clock::time_point last_progress;
};

struct ServiceRecord {
  std::deque<std::string> available_workers;  // with room for another message; least recently used first
  std::deque<QueuedRequest> queue;
  std::size_t workers = 0;
  Clock::time_point unserved_since;  // when it last had no worker
};

std::string request_key(std::string_view client, std::string_view request_id) {
  std::string key;
  key.reserve(client.size() + 1 + request_id.size());
  key.append(client).push_back('\0');
  key.append(request_id);
  return key;
}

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
    snapshot.requests_redelivered = requests_redelivered_.load();
    snapshot.duplicates_dropped = duplicates_dropped_.load();
    snapshot.replies_forwarded = replies_forwarded_.load();
    snapshot.malformed_messages = malformed_messages_.load();
    snapshot.workers_expired = workers_expired_.load();
    snapshot.workers_stalled = workers_stalled_.load();
    return snapshot;
  }

  void run() {
    spdlog::info("broker: listening on {} (heartbeat {} ms, liveness {}, stall {} ms, unserved {} ms)", endpoint_,
                 options_.heartbeat.interval.count(), options_.heartbeat.liveness, options_.stall_timeout.count(),
                 options_.unserved_timeout.count());
    next_heartbeat_ = Clock::now() + options_.heartbeat.interval;
    while (!stop_requested_.load()) {
      zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0},
                                 {nullptr, wakeup_.read_fd(), ZMQ_POLLIN, 0}};
      try {
        zmq::poll(items, 2, mdp::poll_timeout_until(next_heartbeat_, Clock::now()));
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
      // Deadlines, unserved services and stalls are checked once an interval: they are
      // seconds-scale, and a check walks every request held.
      if (now >= next_heartbeat_) {
        drop_stalled_workers(now);
        reject_expired_requests(now);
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

  enum class Where { kQueued, kHeld };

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
    if (!service.starts_with("mmi.")) dispatch(service);
  }

  void enqueue(const std::string& client, const std::string& service, std::string request_id, zmq::message_t body,
               std::uint64_t ttl_ms) {
    ++requests_received_;
    if (service == mdp::kServiceDiscovery) return answer_service_discovery(client, request_id, frame_view(body));
    if (service == mdp::kServiceCapacity) return answer_service_capacity(client, request_id, frame_view(body));
    auto& record = service_record(service);
    std::string key = request_key(client, request_id);
    if (const auto known = where_.find(key); known != where_.end()) {
      // Sent again: a copy still queued is replaced; one a worker holds stays with that worker.
      if (known->second == Where::kHeld) {
        ++duplicates_dropped_;
        spdlog::debug("broker: request {} of client {} sent again while a worker holds it; left with that worker",
                      printable(request_id), printable(client));
        return;
      }
      for (auto& queued : record.queue)
        if (queued.client == client && queued.request_id == request_id) {
          queued.body = std::move(body);
          return;
        }
    }
    if (record.queue.size() >= options_.max_queued_requests) {
      return reject(client, service, request_id, travel::v1::STATUS_CODE_RESOURCE_EXHAUSTED,
                    "queue for service '" + printable(service) + "' is full (" +
                        std::to_string(record.queue.size()) + " requests waiting for a worker)");
    }
    const auto now = Clock::now();
    QueuedRequest request{client, std::move(request_id), std::move(body), std::nullopt, now};
    if (ttl_ms > 0) request.deadline = now + std::chrono::milliseconds(ttl_ms);
    where_[std::move(key)] = Where::kQueued;
    if (record.workers == 0)
      spdlog::debug("broker: request {} for '{}' waits: no worker of it is registered", printable(request.request_id),
                    printable(service));
    record.queue.push_back(std::move(request));
  }

  ServiceRecord& service_record(const std::string& service) {
    auto [it, inserted] = services_.try_emplace(service);
    if (inserted) it->second.unserved_since = Clock::now();
    return it->second;
  }

  void answer_service_discovery(const std::string& client, const std::string& request_id,
                                std::string_view asked_service) {
    auto found = services_.find(std::string(asked_service));
    bool known = found != services_.end() && found->second.workers > 0;
    send_to_client(client, ClientCommand::kReply, mdp::kServiceDiscovery, request_id,
                   make_frame(known ? "200" : "404"));
  }

  void answer_service_capacity(const std::string& client, const std::string& request_id,
                               std::string_view asked_service) {
    std::size_t capacity = 0;
    for (const auto& [identity, worker] : workers_)
      if (worker.service == asked_service) capacity += worker.batch * worker.concurrency;
    send_to_client(client, ClientCommand::kReply, mdp::kServiceCapacity, request_id,
                   make_frame(std::to_string(capacity) + " " + std::to_string(options_.max_queued_requests)));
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
    const auto now = Clock::now();
    if (known != workers_.end()) known->second.expiry = now + options_.heartbeat.expiry();
    std::size_t frame_count = frames.size() - 1;

    switch (command) {
      case WorkerCommand::kReady: {
        if (frame_count < mdp::kWorkerReadyFrames || frame_count > mdp::kWorkerReadyFrames + 2) {
          return malformed(identity, "worker READY has " + std::to_string(frame_count) + " frames");
        }
        std::string service(frame_view(frames[4]));
        if (service.empty() || service.starts_with("mmi.")) {
          malformed(identity, "worker READY names no usable service '" + service + "'");
          send_to_worker(identity, WorkerCommand::kDisconnect);
          return;
        }
        std::size_t sizes[2] = {1, 1};  // batch, concurrency
        for (std::size_t i = 0; i + mdp::kWorkerReadyFrames < frame_count; ++i) {
          const auto asked = parse_decimal(frame_view(frames[5 + i]));
          if (!asked || *asked == 0) {
            malformed(identity, std::string("worker READY ") + (i == 0 ? "batch" : "concurrency") + " '" +
                                    printable(frame_view(frames[5 + i])) + "' is not a positive number");
            send_to_worker(identity, WorkerCommand::kDisconnect);
            return;
          }
          sizes[i] = static_cast<std::size_t>(std::min<std::uint64_t>(*asked, mdp::kMaxBatch));
        }
        if (known != workers_.end()) {
          malformed(identity, "READY from an already registered worker");
          remove_worker(identity, "it registered again");
          send_to_worker(identity, WorkerCommand::kDisconnect);
          return;
        }
        register_worker(identity, service, sizes[0], sizes[1]);
        return dispatch(service);
      }
      case WorkerCommand::kReply:
      case WorkerCommand::kError: {
        if (frame_count != mdp::kWorkerReplyFrames) {
          return malformed(identity, "worker " + std::string(mdp::to_string(command)) + " has " +
                                         std::to_string(frame_count) + " frames");
        }
        if (!registered(identity, known)) return;
        auto& worker = known->second;
        const std::string service = worker.service;
        const std::string client(frame_view(frames[4]));
        if (release(worker, client, frame_view(frames[5]), now)) {
          auto client_command = command == WorkerCommand::kReply ? ClientCommand::kReply : ClientCommand::kError;
          send_to_client(client, client_command, service, frame_view(frames[5]), std::move(frames[6]));
          ++replies_forwarded_;
        }
        make_available(identity, worker);
        return dispatch(service);
      }
      case WorkerCommand::kReplies: {
        if (frame_count < 3 + mdp::kWorkerRepliesItemFrames || (frame_count - 3) % mdp::kWorkerRepliesItemFrames != 0) {
          return malformed(identity, "worker REPLIES has " + std::to_string(frame_count) + " frames, expected 3 + 4 per reply");
        }
        if (!registered(identity, known)) return;
        const std::string service = known->second.service;
        forward_replies(identity, known->second, service, frames, now);
        make_available(identity, known->second);
        return dispatch(service);
      }
      case WorkerCommand::kHeartbeat:
        if (frame_count != mdp::kWorkerSignalFrames && frame_count != mdp::kWorkerSignalFrames + 1) {
          return malformed(identity, "worker HEARTBEAT has " + std::to_string(frame_count) +
                                         " frames");
        }
        if (known == workers_.end()) {
          spdlog::info("broker: heartbeat from unregistered worker {}; telling it to reconnect",
                       printable(identity));
          send_to_worker(identity, WorkerCommand::kDisconnect);
        } else if (frame_count == mdp::kWorkerSignalFrames + 1) {
          note_progress(known->second, parse_decimal(frame_view(frames[4])), now);
        }
        return;
      case WorkerCommand::kDisconnect:
        if (known != workers_.end()) {
          spdlog::info("broker: worker {} of '{}' disconnected", printable(identity),
                       known->second.service);
          remove_worker(identity, "it disconnected");
        }
        return;
      case WorkerCommand::kRequest:
      case WorkerCommand::kRequests:
        return malformed(identity, "worker sent REQUEST, which only the broker sends");
    }
    malformed(identity, "unknown worker command " + printable(frame_view(frames[3])));
  }

  static void note_progress(WorkerRecord& worker, std::optional<std::uint64_t> progress, Clock::time_point now) {
    if (!progress) return;
    if (!worker.reports_progress || *progress != worker.progress) worker.last_progress = now;
    worker.reports_progress = true;
    worker.progress = *progress;
  }

  // False (and the worker told to reconnect) for a reply from a worker the broker does not know.
  bool registered(const std::string& identity, std::unordered_map<std::string, WorkerRecord>::iterator known) {
    if (known != workers_.end()) return true;
    spdlog::warn("broker: reply from unregistered worker {}; telling it to reconnect", printable(identity));
    send_to_worker(identity, WorkerCommand::kDisconnect);
    return false;
  }

  // Takes an answered request off its worker; false when the client was already told otherwise
  // (its deadline passed while the worker held it).
  bool release(WorkerRecord& worker, std::string_view client, std::string_view request_id, Clock::time_point now) {
    worker.last_progress = now;
    for (auto job = worker.jobs.begin(); job != worker.jobs.end(); ++job) {
      for (auto item = job->begin(); item != job->end(); ++item) {
        if (item->client != client || item->request_id != request_id) continue;
        const bool answered = item->answered;
        if (!answered) where_.erase(request_key(client, request_id));
        job->erase(item);
        if (job->empty()) worker.jobs.erase(job);
        return !answered;
      }
    }
    return true;  // not held (sent again meanwhile, or a worker that answers what it was not given)
  }

  // A worker's REPLIES, one REPLIES per client they are for (frames: 0x08 then 4 per reply).
  void forward_replies(const std::string& identity, WorkerRecord& worker, const std::string& service, Frames& frames,
                       Clock::time_point now) {
    std::unordered_map<std::string, Frames> by_client;
    for (std::size_t i = 4; i + 3 < frames.size(); i += mdp::kWorkerRepliesItemFrames) {
      const auto worker_command = command_byte(frames[i]);
      const bool ok = worker_command == static_cast<std::uint8_t>(WorkerCommand::kReply);
      if (!ok && worker_command != static_cast<std::uint8_t>(WorkerCommand::kError)) {
        malformed(identity, "REPLIES item command is neither REPLY nor ERROR");
        continue;
      }
      std::string client(frame_view(frames[i + 1]));
      if (!release(worker, client, frame_view(frames[i + 2]), now)) continue;
      auto& out = by_client[std::move(client)];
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

  void register_worker(const std::string& identity, const std::string& service, std::size_t batch,
                       std::size_t concurrency) {
    const auto now = Clock::now();
    WorkerRecord worker;
    worker.service = service;
    worker.expiry = now + options_.heartbeat.expiry();
    worker.batch = batch;
    worker.concurrency = concurrency;
    worker.last_progress = now;
    workers_[identity] = std::move(worker);
    auto& record = service_record(service);
    ++record.workers;
    record.available_workers.push_back(identity);
    spdlog::info("broker: worker {} ready for '{}' ({} registered, batches of up to {}, {} at once)", printable(identity),
                 service, record.workers, batch, concurrency);
  }

  // Back in line once it has room for another message.
  void make_available(const std::string& identity, WorkerRecord& worker) {
    if (worker.listed || worker.jobs.size() >= worker.concurrency) return;
    worker.listed = true;
    services_[worker.service].available_workers.push_back(identity);
  }

  // What the worker held goes back to the front of its service's queue, in order, for another
  // worker; a request lost this way too often fails instead.
  void remove_worker(const std::string& identity, const std::string& why) {
    auto found = workers_.find(identity);
    if (found == workers_.end()) return;
    WorkerRecord worker = std::move(found->second);
    workers_.erase(found);
    auto& record = services_[worker.service];
    std::erase(record.available_workers, identity);
    if (--record.workers == 0) record.unserved_since = Clock::now();
    std::size_t redelivered = 0;
    for (auto job = worker.jobs.rbegin(); job != worker.jobs.rend(); ++job) {
      for (auto item = job->rbegin(); item != job->rend(); ++item) {
        if (item->answered) continue;
        const std::string key = request_key(item->client, item->request_id);
        if (++item->redeliveries > options_.max_redeliveries) {
          where_.erase(key);
          reject(item->client, worker.service, item->request_id, travel::v1::STATUS_CODE_UNAVAILABLE,
                 "the worker of service '" + printable(worker.service) + "' that held it was lost " +
                     std::to_string(item->redeliveries) + " times (the last time because " + why + ")");
          continue;
        }
        where_[key] = Where::kQueued;
        record.queue.push_front(std::move(*item));
        ++redelivered;
      }
    }
    requests_redelivered_ += redelivered;
    if (redelivered > 0)
      spdlog::warn("broker: {} requests of worker {} of '{}' go to another worker: {}", redelivered,
                   printable(identity), worker.service, why);
    dispatch(worker.service);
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

  // Each worker with room (least recently used first) takes its share of the queue: one
  // request, or for a worker that takes batches up to ceil(queued / workers of the service), so
  // that a busy worker's share is left for it or for the next worker to have room.
  void dispatch(const std::string& service) {
    auto found_service = services_.find(service);
    if (found_service == services_.end()) return;
    auto& record = found_service->second;
    const std::size_t workers = std::max<std::size_t>(record.workers, 1);
    const std::size_t share = (record.queue.size() + workers - 1) / workers;
    const auto now = Clock::now();
    while (!record.available_workers.empty() && !record.queue.empty()) {
      std::string identity = std::move(record.available_workers.front());
      record.available_workers.pop_front();
      WorkerRecord& worker = workers_.at(identity);
      worker.listed = false;
      const std::size_t want = std::max<std::size_t>(1, std::min(worker.batch, share));
      HeldJob batch;
      while (batch.size() < want && !record.queue.empty()) {
        batch.push_back(std::move(record.queue.front()));
        record.queue.pop_front();
      }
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
        for (auto it = batch.rbegin(); it != batch.rend(); ++it) record.queue.push_front(std::move(*it));
        remove_worker(identity, "it could not be reached");
        return;  // remove_worker dispatched what is left
      }
      for (const auto& request : batch) where_[request_key(request.client, request.request_id)] = Where::kHeld;
      if (worker.jobs.empty()) worker.last_progress = now;
      requests_dispatched_ += batch.size();
      worker.jobs.push_back(std::move(batch));
      make_available(identity, worker);
    }
  }

  void reject_expired_requests(Clock::time_point now) {
    for (auto& [service, record] : services_) {
      const bool unserved = record.workers == 0 && now - record.unserved_since >= options_.unserved_timeout;
      auto expired = [&](QueuedRequest& request) {
        const bool late = request.deadline && *request.deadline <= now;
        if (!late && !(unserved && now - request.enqueued >= options_.unserved_timeout)) return false;
        where_.erase(request_key(request.client, request.request_id));
        if (late) {
          reject(request.client, service, request.request_id, travel::v1::STATUS_CODE_DEADLINE_EXCEEDED,
                 "its deadline passed while it waited for a worker of service '" + printable(service) + "'");
        } else {
          reject(request.client, service, request.request_id, travel::v1::STATUS_CODE_UNAVAILABLE,
                 "no worker of service '" + printable(service) + "' was registered for " +
                     std::to_string(options_.unserved_timeout.count()) + " ms");
        }
        return true;
      };
      std::erase_if(record.queue, expired);
    }
    for (auto& [identity, worker] : workers_)
      for (auto& job : worker.jobs)
        for (auto& request : job) {
          if (request.answered || !request.deadline || *request.deadline > now) continue;
          request.answered = true;
          where_.erase(request_key(request.client, request.request_id));
          reject(request.client, worker.service, request.request_id, travel::v1::STATUS_CODE_DEADLINE_EXCEEDED,
                 "its deadline passed while worker " + printable(identity) + " of service '" +
                     printable(worker.service) + "' worked on it");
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
      remove_worker(identity, "it went silent");
    }
  }

  // A worker that says how it progresses, holds requests, and neither progressed nor answered
  // for the stall timeout: told to reconnect, and what it holds given to another worker.
  void drop_stalled_workers(Clock::time_point now) {
    std::vector<std::string> stalled;
    for (const auto& [identity, worker] : workers_)
      if (worker.reports_progress && !worker.jobs.empty() && now - worker.last_progress >= options_.stall_timeout)
        stalled.push_back(identity);
    for (const auto& identity : stalled) {
      spdlog::warn("broker: worker {} of '{}' made no progress for {} ms while holding requests; dropped",
                   printable(identity), workers_[identity].service, options_.stall_timeout.count());
      ++workers_stalled_;
      send_to_worker(identity, WorkerCommand::kDisconnect);
      remove_worker(identity, "it stalled");
    }
  }

  // Workers hear the broker is alive; each client hears which of its requests the broker holds.
  void send_heartbeats() {
    std::vector<std::string> unreachable;
    for (const auto& [identity, worker] : workers_) {
      if (!send_to_worker(identity, WorkerCommand::kHeartbeat)) unreachable.push_back(identity);
    }
    std::unordered_map<std::string_view, Frames> held_for;
    const auto mention = [&](const QueuedRequest& request) {
      if (request.answered) return;
      auto& frames = held_for[request.client];
      if (frames.empty()) {
        frames.push_back(make_frame(request.client));
        frames.push_back(make_frame(""));
        frames.push_back(make_frame(mdp::kClientHeader));
        frames.push_back(make_command_frame(static_cast<std::uint8_t>(ClientCommand::kHeartbeat)));
      }
      frames.push_back(make_frame(request.request_id));
    };
    for (const auto& [service, record] : services_)
      for (const auto& request : record.queue) mention(request);
    for (const auto& [identity, worker] : workers_)
      for (const auto& job : worker.jobs)
        for (const auto& request : job) mention(request);
    for (auto& [client, frames] : held_for) try_send(socket_, frames);
    for (const auto& identity : unreachable) {
      spdlog::warn("broker: worker {} of '{}' unreachable; dropped", printable(identity),
                   workers_[identity].service);
      remove_worker(identity, "it could not be reached");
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
  std::unordered_map<std::string, Where> where_;  // every request queued or held, by request_key
  Clock::time_point next_heartbeat_{};

  std::atomic<std::uint64_t> requests_received_{0};
  std::atomic<std::uint64_t> requests_dispatched_{0};
  std::atomic<std::uint64_t> requests_rejected_{0};
  std::atomic<std::uint64_t> requests_redelivered_{0};
  std::atomic<std::uint64_t> duplicates_dropped_{0};
  std::atomic<std::uint64_t> replies_forwarded_{0};
  std::atomic<std::uint64_t> malformed_messages_{0};
  std::atomic<std::uint64_t> workers_expired_{0};
  std::atomic<std::uint64_t> workers_stalled_{0};
};

Broker::Broker(zmq::context_t& context, BrokerOptions options)
    : impl_(std::make_unique<Impl>(context, std::move(options))) {}

Broker::~Broker() = default;

const std::string& Broker::endpoint() const { return impl_->endpoint(); }

void Broker::run() { impl_->run(); }

void Broker::stop() noexcept { impl_->stop(); }

BrokerCounters Broker::counters() const { return impl_->counters(); }

}  // namespace travel::net
