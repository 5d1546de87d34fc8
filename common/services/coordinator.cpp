#include "common/services/coordinator.hpp"

#include <spdlog/spdlog.h>
#include <zmq_addon.hpp>

#include <algorithm>

#include "common/net/status.hpp"
#include "common/services/coordinator_impl.hpp"
#include "common/services/stage_handlers.hpp"

// The coordinator's loop and its clients; the rest of its work is in the files
// coordinator_impl.hpp names.

namespace travel::services {

Coordinator::Impl::Impl(zmq::context_t& context, CoordinatorOptions options)
    : options_(std::move(options)),
      frontend_(context, zmq::socket_type::router),
      client_(context, net::ClientOptions{options_.broker, options_.retry, net::mdp::kDefaultMaxMessageSize, options_.security}) {
  frontend_.set(zmq::sockopt::maxmsgsize, net::mdp::kDefaultMaxMessageSize);
  frontend_.set(zmq::sockopt::linger, 0);
  net::secure_server_socket(frontend_, options_.security, options_.bind, "coordinator");
  if (options_.security.enabled()) zap_.emplace(context, options_.security.allow_list, "coordinator");
  frontend_.bind(options_.bind);
  for (const std::string& stage : kStageServices) {
    const OptionEntries entries = stage_options(options_.run_options, stage);
    stage_options_[stage] = {options_digest(entries), {entries.begin(), entries.end()}};
  }
}

void Coordinator::Impl::run(const std::atomic<bool>& stopping) {
  while (!stopping) {
    zmq::pollitem_t items[] = {{frontend_.handle(), 0, ZMQ_POLLIN, 0}, {client_.socket_handle(), 0, ZMQ_POLLIN, 0}};
    auto timeout = std::chrono::milliseconds(100);
    if (const auto due = client_.next_deadline())
      timeout = std::min(timeout, net::mdp::poll_timeout_until(*due, net::mdp::Clock::now()));
    try {
      zmq::poll(items, 2, timeout);
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
    if (items[0].revents & ZMQ_POLLIN) drain_frontend();
    admit();
    // Also when nothing arrived: an attempt whose time is up is retried or failed here.
    if (client_.in_flight() > 0)
      for (auto& reply : client_.poll(std::chrono::milliseconds(0))) handle_reply(reply);
    announce_finished();
    ask_capacities();
    log_load();
  }
}

void Coordinator::Impl::drain_frontend() {
  while (true) {
    std::vector<zmq::message_t> frames;
    const auto received = zmq::recv_multipart(frontend_, std::back_inserter(frames), zmq::recv_flags::dontwait);
    if (!received) return;
    if (frames.size() != 2) {
      spdlog::warn("client message with {} frames instead of identity + body: dropped", frames.size());
      continue;
    }
    const std::string client = frames[0].to_string();
    v1::ClientMessage message;
    if (!message.ParseFromArray(frames[1].data(), static_cast<int>(frames[1].size()))) {
      spdlog::warn("client {}: ClientMessage of {} bytes does not parse: rejected", hex(client), frames[1].size());
      reject(client, "travel.v1.ClientMessage does not parse");
      continue;
    }
    handle_client(client, message);
  }
}

void Coordinator::Impl::handle_client(const std::string& client, const v1::ClientMessage& message) {
  switch (message.kind_case()) {
    case v1::ClientMessage::kOpenRun: return open_run(client, message.open_run());
    case v1::ClientMessage::kEpisodes: {
      auto it = runs_.find(message.episodes().run_id());
      if (it == runs_.end()) {
        reject(client, "episodes for run '" + message.episodes().run_id() + "', which is not open");
        return;
      }
      for (const auto& e : message.episodes().episodes())
        if (e.reference().empty()) {  // reference[0] is the start every stage plans from
          reject(client, "episode '" + e.id() + "' of run '" + message.episodes().run_id() + "' has no reference path");
          return;
        }
      it->second.client = client;
      return receive_episodes(it->second, message.episodes());
    }
    case v1::ClientMessage::kCloseRun: {
      auto it = runs_.find(message.close_run().run_id());
      if (it == runs_.end()) {
        reject(client, "close for run '" + message.close_run().run_id() + "', which is not open");
        return;
      }
      it->second.client = client;
      it->second.closing = true;
      it->second.expected = message.close_run().episodes();
      maybe_close(it->second);
      return;
    }
    default:
      reject(client, "ClientMessage carries nothing");
  }
}

void Coordinator::Impl::accept(const Run& run) {
  v1::CoordinatorMessage out;
  out.mutable_run_accepted()->set_run_id(run.id);
  out.mutable_run_accepted()->set_window(static_cast<uint32_t>(options_.window));
  out.mutable_run_accepted()->set_finished_before(run.finished);
  reply_to(run.client, out);
}

void Coordinator::Impl::episode_done(const Run& run, const Finished& finished) {
  v1::CoordinatorMessage done;
  auto* episode = done.mutable_episode_done();
  episode->set_run_id(run.id);
  episode->set_episode_id(finished.episode.episode_id);
  episode->set_sequence(finished.episode.sequence);
  episode->set_error(finished.episode.error);
  episode->set_record(finished.record);
  episode->set_prediction(finished.prediction);
  reply_to(run.client, done);
}

void Coordinator::Impl::reply_to(const std::string& client, const v1::CoordinatorMessage& message) {
  const std::string body = message.SerializeAsString();  // must outlive the buffers
  std::array<zmq::const_buffer, 2> frames{zmq::buffer(client), zmq::buffer(body)};
  try {
    zmq::send_multipart(frontend_, frames, zmq::send_flags::dontwait);
  } catch (const zmq::error_t& e) {
    spdlog::warn("client {}: reply not delivered: {}", hex(client), e.what());
  }
}

void Coordinator::Impl::reject(const std::string& client, const std::string& why) {
  v1::CoordinatorMessage m;
  *m.mutable_rejected() = net::make_status(v1::STATUS_CODE_INVALID_ARGUMENT, why);
  reply_to(client, m);
}

void Coordinator::Impl::log_load() {
  const auto now = std::chrono::steady_clock::now();
  if (now < next_status_ || (flights_.empty() && runs_.empty())) return;
  next_status_ = now + options_.status_interval;
  size_t queued = 0;
  for (const auto& [id, run] : runs_) queued += run.queued.size();
  size_t waiting = 0;
  for (const auto& [service, load] : load_) waiting += load.waiting.size();
  spdlog::info("load: {} runs, {} episodes in flight, {} queued, {} requests outstanding, {} waiting for room",
               runs_.size(), flights_.size(), queued, client_.in_flight(), waiting);
}

Coordinator::Coordinator(zmq::context_t& context, CoordinatorOptions options)
    : impl_(std::make_unique<Impl>(context, std::move(options))) {}
Coordinator::~Coordinator() = default;
std::string Coordinator::endpoint() const { return impl_->endpoint(); }
void Coordinator::run() { impl_->run(stopping_); }

}  // namespace travel::services
