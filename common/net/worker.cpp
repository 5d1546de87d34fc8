#include "common/net/worker.hpp"

#include <atomic>
#include <deque>
#include <exception>
#include <optional>
#include <thread>
#include <utility>

#include <spdlog/spdlog.h>

#include "common/net/frames.hpp"
#include "common/net/service_error.hpp"
#include "common/net/status.hpp"
#include "common/net/wakeup_pipe.hpp"

namespace travel::net {
namespace {

using mdp::Clock;
using mdp::WorkerCommand;

// One request being handled on its own thread. `connection` says which broker connection it
// came from: a reply for an earlier connection would reach a broker that never sent it.
struct Job {
  std::string client;
  std::string request_id;
  std::uint64_t connection = 0;
  std::atomic<bool> done{false};
  std::optional<travel::v1::Status> failure;
  std::string reply;
  std::thread thread;
};

}  // namespace

class Worker::Impl {
 public:
  Impl(zmq::context_t& context, WorkerOptions options, RequestHandler handler)
      : context_(context), options_(std::move(options)), handler_(std::move(handler)) {
    // Here rather than at the first connect, in run(): a misconfigured worker fails at once.
    require_curve_off_loopback(options_.security, options_.broker_endpoint, "worker '" + options_.service + "'", false);
    if (options_.security.enabled()) require_curve();
  }

  ~Impl() {
    if (job_ && job_->thread.joinable()) job_->thread.join();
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
    if (job_ && context_alive) {
      finish_job();
    } else if (job_) {
      job_->thread.join();
      job_.reset();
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
      if (items[0].revents & ZMQ_POLLIN) receive_pending_messages();
      if (job_ && job_->done.load()) finish_job();
      if (!socket_) continue;

      auto now = Clock::now();
      if (now >= broker_expiry_) {
        spdlog::warn("worker '{}': broker {} silent for {} ms; reconnecting", options_.service,
                     options_.broker_endpoint, options_.heartbeat.expiry().count());
        reconnect();
        continue;
      }
      if (now >= next_heartbeat_) {
        send_signal(WorkerCommand::kHeartbeat);
        next_heartbeat_ = now + options_.heartbeat.interval;
      }
    }
  }

  void connect() {
    socket_.emplace(context_, zmq::socket_type::dealer);
    socket_->set(zmq::sockopt::linger, 0);
    socket_->set(zmq::sockopt::maxmsgsize, options_.max_message_size);
    secure_client_socket(*socket_, options_.security, options_.broker_endpoint, "worker '" + options_.service + "'");
    socket_->connect(options_.broker_endpoint);
    ++connection_;
    auto ready = make_frames({"", mdp::kWorkerHeader, "", options_.service});
    ready[2] = make_command_frame(static_cast<std::uint8_t>(WorkerCommand::kReady));
    try_send(*socket_, ready);
    auto now = Clock::now();
    broker_expiry_ = now + options_.heartbeat.expiry();
    next_heartbeat_ = now + options_.heartbeat.interval;
    spdlog::info("worker '{}': connected to {}", options_.service, options_.broker_endpoint);
  }

  void reconnect() {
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
        if (job_) {
          backlog_.push_back(std::move(frames));
        } else {
          start_job(frames);
        }
        return true;
      default:
        break;
    }
    spdlog::warn("worker '{}': unexpected {}-frame command {} from the broker; ignored",
                 options_.service, frames.size(), printable(frame_view(frames[2])));
    return true;
  }

  void start_job(Frames& request) {
    job_ = std::make_unique<Job>();
    job_->client = std::string(frame_view(request[3]));
    job_->request_id = std::string(frame_view(request[4]));
    job_->connection = connection_;
    job_->thread = std::thread([this, job = job_.get(), body = std::string(frame_view(request[5]))] {
      run_handler(*job, body);
      job->done.store(true);
      wakeup_.notify();
    });
  }

  void run_handler(Job& job, const std::string& body) {
    try {
      job.reply = handler_(body);
      if (static_cast<std::int64_t>(job.reply.size()) > options_.max_message_size) {
        job.failure = make_status(travel::v1::STATUS_CODE_RESOURCE_EXHAUSTED,
                                  "reply of " + std::to_string(job.reply.size()) +
                                      " bytes exceeds the message size limit of " +
                                      std::to_string(options_.max_message_size));
      }
    } catch (const ServiceError& error) {
      job.failure = make_status(error.code(), error.what());
    } catch (const std::exception& error) {
      job.failure = make_status(travel::v1::STATUS_CODE_INTERNAL,
                                "handler of '" + options_.service + "' failed: " + error.what());
    } catch (...) {
      job.failure = make_status(travel::v1::STATUS_CODE_INTERNAL,
                                "handler of '" + options_.service + "' threw a non-exception");
    }
  }

  void finish_job() {
    job_->thread.join();
    if (job_->failure) {
      ++handler_failures_;
      spdlog::warn("worker '{}': request {} failed: {}", options_.service,
                   printable(job_->request_id), describe(*job_->failure));
    }
    if (socket_ && job_->connection == connection_) {
      auto command = job_->failure ? WorkerCommand::kError : WorkerCommand::kReply;
      Frames reply;
      reply.push_back(make_frame(""));
      reply.push_back(make_frame(mdp::kWorkerHeader));
      reply.push_back(make_command_frame(static_cast<std::uint8_t>(command)));
      reply.push_back(make_frame(job_->client));
      reply.push_back(make_frame(job_->request_id));
      reply.push_back(make_frame(job_->failure ? job_->failure->SerializeAsString() : job_->reply));
      try_send(*socket_, reply);
      ++requests_served_;
    }
    job_.reset();
    if (!backlog_.empty()) {
      Frames next = std::move(backlog_.front());
      backlog_.pop_front();
      start_job(next);
    }
  }

  void send_signal(WorkerCommand command) {
    auto frames = make_frames({"", mdp::kWorkerHeader, ""});
    frames[2] = make_command_frame(static_cast<std::uint8_t>(command));
    try_send(*socket_, frames);
  }

  zmq::context_t& context_;
  WorkerOptions options_;
  RequestHandler handler_;
  std::optional<zmq::socket_t> socket_;
  std::uint64_t connection_ = 0;
  WakeupPipe wakeup_;
  std::atomic<bool> stop_requested_{false};
  std::unique_ptr<Job> job_;
  std::deque<Frames> backlog_;  // requests that arrived while busy; the broker should send none
  Clock::time_point broker_expiry_{};
  Clock::time_point next_heartbeat_{};

  std::atomic<std::uint64_t> requests_served_{0};
  std::atomic<std::uint64_t> handler_failures_{0};
  std::atomic<std::uint64_t> reconnects_{0};
};

Worker::Worker(zmq::context_t& context, WorkerOptions options, RequestHandler handler)
    : impl_(std::make_unique<Impl>(context, std::move(options), std::move(handler))) {}

Worker::~Worker() = default;

void Worker::run() { impl_->run(); }

void Worker::stop() noexcept { impl_->stop(); }

WorkerCounters Worker::counters() const { return impl_->counters(); }

}  // namespace travel::net
