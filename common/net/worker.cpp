#include "common/net/worker.hpp"

#include <algorithm>
#include <atomic>
#include <deque>
#include <exception>
#include <optional>
#include <stdexcept>
#include <utility>

#include <spdlog/spdlog.h>

#include "common/core/abandonment.hpp"
#include "common/net/frames.hpp"
#include "common/net/job_thread.hpp"
#include "common/net/service_error.hpp"
#include "common/net/status.hpp"
#include "common/net/wakeup_pipe.hpp"

namespace travel::net {
namespace {

using mdp::Clock;
using mdp::WorkerCommand;

// One request, or one batch of them, being handled on the job thread. `connection` says
// which broker connection it came from: a reply for an earlier connection would reach a broker
// that never sent it.
struct Job {
  struct Item {
    std::string client;
    std::string request_id;
    std::string body;
    HandlerOutcome outcome;
  };
  std::vector<Item> items;
  bool batch = false;  // came as REQUESTS, answered with REPLIES
  std::uint64_t connection = 0;
  std::atomic<bool> done{false};
  std::atomic<bool> abandoned{false};  // its connection is gone: the broker gave it to another worker
};

// One concurrent job's thread and the job it runs, if any.
struct Slot {
  std::unique_ptr<Job> job;
  JobThread thread;  // after the job: its destructor waits for the job to return
};

HandlerOutcome internal_failure(const std::string& what) {
  return {make_status(travel::v1::STATUS_CODE_INTERNAL, what), {}};
}

BatchHandler one_by_one(RequestHandler handler, std::string service) {
  return [handler = std::move(handler), service = std::move(service)](const std::vector<std::string_view>& bodies) {
    std::vector<HandlerOutcome> out;
    out.reserve(bodies.size());
    for (auto body : bodies) out.push_back(handle_one(handler, body, service));
    return out;
  };
}

}  // namespace

HandlerOutcome handle_one(const RequestHandler& handler, std::string_view body, const std::string& service) {
  try {
    return {std::nullopt, handler(body)};
  } catch (const ServiceError& error) {
    return {make_status(error.code(), error.what()), {}};
  } catch (const std::exception& error) {
    return internal_failure("handler of '" + service + "' failed: " + error.what());
  } catch (...) {
    return internal_failure("handler of '" + service + "' threw a non-exception");
  }
}

class Worker::Impl {
 public:
  Impl(zmq::context_t& context, WorkerOptions options, BatchHandler handler)
      : context_(context), options_(std::move(options)), handler_(std::move(handler)) {
    options_.max_batch = std::clamp<std::size_t>(options_.max_batch, 1, mdp::kMaxBatch);
    options_.concurrency = std::clamp<std::size_t>(options_.concurrency, 1, mdp::kMaxBatch);
    for (std::size_t i = 0; i < options_.concurrency; ++i) slots_.push_back(std::make_unique<Slot>());
    // Here rather than at the first connect, in run(): a misconfigured worker fails at once.
    require_curve_off_loopback(options_.security, options_.broker_endpoint, "worker '" + options_.service + "'", false);
    if (options_.security.enabled()) require_curve();
  }

  void stop() noexcept {
    stop_requested_.store(true);
    wakeup_.notify();
  }

  WorkerCounters counters() const {
    return {requests_served_.load(), handler_failures_.load(), reconnects_.load()};
  }

  void run() {
    bool context_alive = true;
    try {
      connect();
      serve_until_stopped();
    } catch (const zmq::error_t& error) {
      if (error.num() != ETERM) throw;
      context_alive = false;
    }
    backlog_.clear();
    for (auto& slot : slots_) {
      if (!slot->job) continue;
      if (context_alive) {
        finish_job(*slot);
      } else {
        slot->thread.wait();
        slot->job.reset();
      }
    }
    if (socket_ && context_alive) {
      send_signal(WorkerCommand::kDisconnect);
      socket_->set(zmq::sockopt::linger, 100);
    }
    socket_.reset();
    spdlog::info("worker '{}': stopped", options_.service);
  }

 private:
  void serve_until_stopped() {
    tick();
    while (!stop_requested_.load()) {
      zmq::pollitem_t items[] = {{socket_->handle(), 0, ZMQ_POLLIN, 0},
                                 {nullptr, wakeup_.read_fd(), ZMQ_POLLIN, 0}};
      auto due = std::min(next_heartbeat_, broker_expiry_);
      try {
        zmq::poll(items, 2, mdp::poll_timeout_until(due, Clock::now()));
      } catch (const zmq::error_t& error) {
        if (error.num() == EINTR) continue;
        throw;
      }
      if (items[1].revents & ZMQ_POLLIN) wakeup_.drain();
      if (Clock::now() - last_tick() >= options_.heartbeat.expiry()) {
        // Frozen (or starved) past the broker's patience: what it held is someone else's now,
        // and the heartbeats waiting in the socket are stale.
        spdlog::warn("worker '{}': stopped for {} ms, longer than the broker waits; reconnecting", options_.service,
                     std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - last_tick()).count());
        reconnect();
        tick();
        continue;
      }
      tick();
      if (items[0].revents & ZMQ_POLLIN) receive_pending_messages();
      for (auto& slot : slots_)
        if (slot->job && slot->job->done.load()) finish_job(*slot);
      if (!socket_) continue;

      auto now = Clock::now();
      if (now >= broker_expiry_) {
        spdlog::warn("worker '{}': broker {} silent for {} ms; reconnecting", options_.service,
                     options_.broker_endpoint, options_.heartbeat.expiry().count());
        reconnect();
        continue;
      }
      if (now >= next_heartbeat_) {
        send_heartbeat();
        next_heartbeat_ = now + options_.heartbeat.interval;
      }
    }
  }

  // The loop's last turn; handlers read it to tell a worker the broker still counts on.
  void tick() { loop_tick_.store(Clock::now().time_since_epoch().count()); }
  Clock::time_point last_tick() const { return Clock::time_point(Clock::duration(loop_tick_.load())); }

  void connect() {
    socket_.emplace(context_, zmq::socket_type::dealer);
    socket_->set(zmq::sockopt::linger, 0);
    socket_->set(zmq::sockopt::maxmsgsize, options_.max_message_size);
    secure_client_socket(*socket_, options_.security, options_.broker_endpoint, "worker '" + options_.service + "'");
    socket_->connect(options_.broker_endpoint);
    ++connection_;
    auto ready = make_frames({"", mdp::kWorkerHeader, "", options_.service});
    ready[2] = make_command_frame(static_cast<std::uint8_t>(WorkerCommand::kReady));
    if (options_.max_batch > 1 || options_.concurrency > 1) ready.push_back(make_frame(std::to_string(options_.max_batch)));
    if (options_.concurrency > 1) ready.push_back(make_frame(std::to_string(options_.concurrency)));
    try_send(*socket_, ready);
    auto now = Clock::now();
    broker_expiry_ = now + options_.heartbeat.expiry();
    next_heartbeat_ = now + options_.heartbeat.interval;
    spdlog::info("worker '{}': connected to {}", options_.service, options_.broker_endpoint);
  }

  void reconnect() {
    for (auto& slot : slots_)
      if (slot->job) slot->job->abandoned.store(true);
    socket_.reset();
    backlog_.clear();
    ++reconnects_;
    zmq::pollitem_t wake[] = {{nullptr, wakeup_.read_fd(), ZMQ_POLLIN, 0}};
    zmq::poll(wake, 1, options_.reconnect_delay);
    if (stop_requested_.load()) return;
    connect();
  }

  void receive_pending_messages() {
    while (socket_) {
      auto frames = try_receive(*socket_);
      if (!frames) return;
      broker_expiry_ = Clock::now() + options_.heartbeat.expiry();
      if (!handle_message(std::move(*frames))) return;
    }
  }

  // False when the connection was replaced and the remaining input belongs to the old one.
  bool handle_message(Frames frames) {
    if (frames.size() < mdp::kWorkerSignalFrames || frames[0].size() != 0 ||
        frame_view(frames[1]) != mdp::kWorkerHeader || !command_byte(frames[2])) {
      spdlog::warn("worker '{}': malformed message from the broker ({} frames); ignored",
                   options_.service, frames.size());
      return true;
    }
    switch (static_cast<WorkerCommand>(*command_byte(frames[2]))) {
      case WorkerCommand::kHeartbeat:
        return true;
      case WorkerCommand::kDisconnect:
        spdlog::info("worker '{}': broker asked to reconnect", options_.service);
        reconnect();
        return false;
      case WorkerCommand::kRequest:
        if (frames.size() != mdp::kWorkerRequestFrames) break;
        accept(std::move(frames));
        return true;
      case WorkerCommand::kRequests:
        if (frames.size() < 3 + mdp::kWorkerRequestsItemFrames || (frames.size() - 3) % mdp::kWorkerRequestsItemFrames != 0)
          break;
        accept(std::move(frames));
        return true;
      default:
        break;
    }
    spdlog::warn("worker '{}': unexpected {}-frame command {} from the broker; ignored",
                 options_.service, frames.size(), printable(frame_view(frames[2])));
    return true;
  }

  void accept(Frames frames) {
    for (auto& slot : slots_)
      if (!slot->job) return start_job(*slot, frames);
    backlog_.push_back(std::move(frames));
  }

  // frames: "" | MDPW02 | REQUEST | client | request-id | body, or REQUESTS and (client |
  // request-id | body) x N.
  void start_job(Slot& slot, Frames& request) {
    slot.job = std::make_unique<Job>();
    Job& job = *slot.job;
    job.batch = *command_byte(request[2]) == static_cast<std::uint8_t>(WorkerCommand::kRequests);
    job.connection = connection_;
    for (std::size_t i = 3; i + 2 < request.size(); i += mdp::kWorkerRequestsItemFrames)
      job.items.push_back({std::string(frame_view(request[i])), std::string(frame_view(request[i + 1])),
                           std::string(frame_view(request[i + 2])), {}});
    slot.thread.run([this, &job] {
      run_handler(job);
      job.done.store(true);
      wakeup_.notify();
    });
  }

  void run_handler(Job& job) {
    // Wanted while its connection lasts and the worker's loop is not so far behind that the
    // broker has taken this worker for dead (a process frozen, then continued, learns so here
    // before its loop has caught up).
    const StillWanted wanted = [this, &job] {
      const bool behind = Clock::now() - last_tick() >= options_.heartbeat.expiry();  // read before `abandoned`
      return !behind && !job.abandoned.load();
    };
    AbandonmentScope abandonment(&wanted);
    std::vector<std::string_view> bodies;
    for (const auto& item : job.items) bodies.push_back(item.body);
    std::vector<HandlerOutcome> outcomes;
    try {
      outcomes = handler_(bodies);
      if (outcomes.size() != bodies.size())
        throw std::runtime_error("gave " + std::to_string(outcomes.size()) + " outcomes for " +
                                 std::to_string(bodies.size()) + " requests");
    } catch (const std::exception& error) {
      outcomes.assign(bodies.size(), internal_failure("handler of '" + options_.service + "' failed: " + error.what()));
    } catch (...) {
      outcomes.assign(bodies.size(), internal_failure("handler of '" + options_.service + "' threw a non-exception"));
    }
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      auto& outcome = outcomes[i];
      if (!outcome.failure && static_cast<std::int64_t>(outcome.reply.size()) > options_.max_message_size) {
        outcome.failure = make_status(travel::v1::STATUS_CODE_RESOURCE_EXHAUSTED,
                                      "reply of " + std::to_string(outcome.reply.size()) +
                                          " bytes exceeds the message size limit of " +
                                          std::to_string(options_.max_message_size));
        outcome.reply.clear();
      }
      job.items[i].outcome = std::move(outcome);
    }
  }

  void finish_job(Slot& slot) {
    slot.thread.wait();
    std::unique_ptr<Job> job = std::move(slot.job);
    for (const auto& item : job->items) {
      if (!item.outcome.failure) continue;
      ++handler_failures_;
      spdlog::warn("worker '{}': request {} failed: {}", options_.service, printable(item.request_id),
                   describe(*item.outcome.failure));
    }
    if (socket_ && job->connection == connection_) {
      if (job->batch) {
        send_replies(job->items);
      } else {
        const auto& item = job->items.front();
        const auto& outcome = item.outcome;
        auto command = outcome.failure ? WorkerCommand::kError : WorkerCommand::kReply;
        Frames reply;
        reply.push_back(make_frame(""));
        reply.push_back(make_frame(mdp::kWorkerHeader));
        reply.push_back(make_command_frame(static_cast<std::uint8_t>(command)));
        reply.push_back(make_frame(item.client));
        reply.push_back(make_frame(item.request_id));
        reply.push_back(make_frame(outcome.failure ? outcome.failure->SerializeAsString() : outcome.reply));
        try_send(*socket_, reply);
      }
      requests_served_ += job->items.size();
    }
    if (!backlog_.empty()) {
      Frames next = std::move(backlog_.front());
      backlog_.pop_front();
      start_job(slot, next);
    }
  }

  // REPLIES messages, each under the size limit.
  void send_replies(const std::vector<Job::Item>& items) {
    Frames message;
    std::int64_t bytes = 0;
    auto flush = [&] {
      if (message.size() > 3) try_send(*socket_, message);
      message.clear();
      bytes = 0;
    };
    for (const auto& item : items) {
      const auto& outcome = item.outcome;
      std::string body = outcome.failure ? outcome.failure->SerializeAsString() : outcome.reply;
      const auto size = static_cast<std::int64_t>(body.size() + item.client.size() + item.request_id.size() + 64);
      if (message.size() > 3 && bytes + size > options_.max_message_size) flush();
      if (message.empty()) {
        message.push_back(make_frame(""));
        message.push_back(make_frame(mdp::kWorkerHeader));
        message.push_back(make_command_frame(static_cast<std::uint8_t>(WorkerCommand::kReplies)));
      }
      auto command = outcome.failure ? WorkerCommand::kError : WorkerCommand::kReply;
      message.push_back(make_command_frame(static_cast<std::uint8_t>(command)));
      message.push_back(make_frame(item.client));
      message.push_back(make_frame(item.request_id));
      message.push_back(make_frame(body));
      bytes += size;
    }
    flush();
  }

  void send_heartbeat() {
    auto frames = make_frames({"", mdp::kWorkerHeader, ""});
    frames[2] = make_command_frame(static_cast<std::uint8_t>(WorkerCommand::kHeartbeat));
    if (options_.progress) frames.push_back(make_frame(std::to_string(options_.progress())));
    try_send(*socket_, frames);
  }

  void send_signal(WorkerCommand command) {
    auto frames = make_frames({"", mdp::kWorkerHeader, ""});
    frames[2] = make_command_frame(static_cast<std::uint8_t>(command));
    try_send(*socket_, frames);
  }

  zmq::context_t& context_;
  WorkerOptions options_;
  BatchHandler handler_;
  std::optional<zmq::socket_t> socket_;
  std::uint64_t connection_ = 0;
  WakeupPipe wakeup_;
  std::atomic<bool> stop_requested_{false};
  std::deque<Frames> backlog_;  // requests that arrived with every slot busy (after a reconnect)
  std::atomic<Clock::rep> loop_tick_{0};
  Clock::time_point broker_expiry_{};
  Clock::time_point next_heartbeat_{};

  std::atomic<std::uint64_t> requests_served_{0};
  std::atomic<std::uint64_t> handler_failures_{0};
  std::atomic<std::uint64_t> reconnects_{0};
  // Last: their threads end (after the job in hand) before the members they use.
  std::vector<std::unique_ptr<Slot>> slots_;
};

Worker::Worker(zmq::context_t& context, WorkerOptions options, BatchHandler handler)
    : impl_(std::make_unique<Impl>(context, std::move(options), std::move(handler))) {}

Worker::Worker(zmq::context_t& context, WorkerOptions options, RequestHandler handler)
    : Worker(context, options, one_by_one(std::move(handler), options.service)) {}

Worker::~Worker() = default;

void Worker::run() { impl_->run(); }

void Worker::stop() noexcept { impl_->stop(); }

WorkerCounters Worker::counters() const { return impl_->counters(); }

}  // namespace travel::net
