#include "common/run/coordinator_run.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <utility>

#include "common/core/error.hpp"
#include "common/services/codec.hpp"

namespace travel {

std::string default_run_id() {
  char host[256] = "host";
  ::gethostname(host, sizeof host - 1);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  return fmt::format("{}-{}-{}", host, ::getpid(), ms);
}

namespace {

// An EpisodeDone without a record (the evaluator lost it): an error record of its own, so that
// the run's files still have one line per episode.
RunRecord lost_record(uint64_t sequence, const std::string& id, const std::string& error) {
  const std::string why = error.empty() ? "the services sent no record of it" : error;
  return {sequence, id, why, nlohmann::json{{"id", id}, {"error", why}}.dump(),
          nlohmann::json{{"instr_id", id}, {"trajectory", nlohmann::json::array()}}.dump()};
}

}  // namespace

CoordinatorRun::CoordinatorRun(const std::string& coordinator, CoordinatorRunOptions options)
    : connection_(coordinator, options.silence_timeout, options.security), options_(std::move(options)) {
  if (options_.run_id.empty()) options_.run_id = default_run_id();
  open();
  while (!accepted_) {
    if (!pump(Clock::now() + std::chrono::milliseconds(200)) && Clock::now() - last_heard_ > options_.silence_timeout)
      throw silent();
  }
}

Error CoordinatorRun::silent() const {
  return Error(fmt::format("the coordinator at {} sent nothing for {} s: is it running (travel-launch prints "
                           "'ready coordinator=ENDPOINT'), and is the endpoint right?",
                           connection_.endpoint(), std::chrono::duration<double>(options_.silence_timeout).count()));
}

void CoordinatorRun::open() {
  v1::ClientMessage open;
  open.mutable_open_run()->set_run_id(options_.run_id);
  open.mutable_open_run()->set_out_dir(options_.evaluator_out_dir);
  open.mutable_open_run()->set_split(options_.split);
  open.mutable_open_run()->set_repeated_ids(options_.repeated_ids);
  connection_.send(open);
}

void CoordinatorRun::submit(std::vector<Episode> episodes) {
  if (closing_asked_) throw Error("run " + options_.run_id + " is closing: no more episodes");
  for (auto& episode : episodes) episodes_.push_back(std::move(episode));
  done_.resize(episodes_.size(), false);
  sent_at_.resize(episodes_.size());
  if (accepted_) stream();
}

std::optional<RunRecord> CoordinatorRun::next(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (ready_.empty()) {
    if (!pump(deadline)) {
      if (unfinished() > 0 && Clock::now() - last_heard_ > options_.silence_timeout) throw silent();
      return std::nullopt;
    }
  }
  RunRecord record = std::move(ready_.front());
  ready_.pop_front();
  ++taken_;
  return record;
}

RunClosing CoordinatorRun::close() {
  if (unfinished() > 0)
    throw Error("run " + options_.run_id + " closes with " + std::to_string(unfinished()) + " episodes not taken");
  closing_asked_ = true;
  if (accepted_) stream();
  while (!run_finished_) {
    if (!pump(Clock::now() + std::chrono::milliseconds(200)) && Clock::now() - last_heard_ > options_.silence_timeout)
      throw silent();
  }
  closing_.run_seconds = std::chrono::duration<double>(Clock::now() - opened_).count();
  return closing_;
}

bool CoordinatorRun::pump(Clock::time_point deadline) {
  auto event = connection_.next(deadline);
  if (!event) return false;
  last_heard_ = Clock::now();
  if (event->reconnected) {
    lost_at_ = lost_at_.value_or(event->lost_at);
    ++closing_.reconnects;
    spdlog::warn("the coordinator at {} is back: opening run {} again", connection_.endpoint(), options_.run_id);
    accepted_ = false;
    open();
    return true;
  }
  auto& message = *event->message;
  if (message.has_rejected()) {
    // While the run is opened again, what the new coordinator got from before is refused.
    if (!accepted_ && closing_.reconnects > 0) {
      spdlog::info("while reopening: the coordinator refused: {}", message.rejected().message());
      return true;
    }
    throw Error("the coordinator at " + connection_.endpoint() + " rejected the run: " + message.rejected().message());
  }
  if (message.has_run_accepted() && message.run_accepted().run_id() == options_.run_id) {
    on_accepted(message.run_accepted());
  } else if (message.has_episode_done() && message.episode_done().run_id() == options_.run_id) {
    on_done(std::move(*message.mutable_episode_done()));
  } else if (message.has_run_finished() && message.run_finished().run_id() == options_.run_id) {
    on_finished(std::move(*message.mutable_run_finished()));
  }
  if (accepted_) stream();
  return true;
}

void CoordinatorRun::on_accepted(const v1::RunAccepted& accepted) {
  window_ = std::max<uint64_t>(1, accepted.window());
  const bool again = std::exchange(accepted_once_, true);
  accepted_ = true;
  if (!again) {
    spdlog::debug("run {} accepted by {} (window {})", options_.run_id, connection_.endpoint(), window_);
    return;
  }
  // Everything sent and not done goes again, in runs of consecutive sequence numbers.
  uint64_t again_sent = 0;
  for (size_t first = 0; first < sent_;) {
    if (done_[first]) {
      ++first;
      continue;
    }
    size_t end = first;
    while (end < sent_ && !done_[end] && end - first < options_.batch) ++end;
    send_batch(first, end, /*first_time=*/false);
    again_sent += end - first;
    first = end;
  }
  if (close_sent_) send_close();
  closing_.resubmitted += again_sent;
  const double recovery = lost_at_ ? std::chrono::duration<double>(Clock::now() - *lost_at_).count() : 0.0;
  closing_.recovery_seconds.push_back(recovery);
  lost_at_.reset();
  spdlog::warn("run {} resumed: the coordinator had {} episodes finished, {} sent again, {:.2f} s after the "
               "connection came back",
               options_.run_id, accepted.finished_before(), again_sent, recovery);
}

void CoordinatorRun::stream() {
  while (sent_ < episodes_.size() && sent_ - finished_ < window_) {
    const size_t room = window_ - (sent_ - finished_);
    const size_t count = std::min({options_.batch, room, episodes_.size() - sent_});
    send_batch(sent_, sent_ + count, /*first_time=*/true);
    sent_ += count;
  }
  if (closing_asked_ && sent_ == episodes_.size() && !close_sent_) {
    send_close();
    close_sent_ = true;
  }
}

void CoordinatorRun::send_batch(size_t first, size_t end, bool first_time) {
  v1::ClientMessage batch;
  batch.mutable_episodes()->set_run_id(options_.run_id);
  batch.mutable_episodes()->set_first_sequence(first);
  for (size_t i = first; i < end; ++i) *batch.mutable_episodes()->add_episodes() = services::to_proto(episodes_[i]);
  if (first_time) {
    const auto now = Clock::now();
    for (size_t i = first; i < end; ++i) sent_at_[i] = now;
  }
  connection_.send(batch);
}

void CoordinatorRun::send_close() {
  v1::ClientMessage close;
  close.mutable_close_run()->set_run_id(options_.run_id);
  close.mutable_close_run()->set_episodes(episodes_.size());
  connection_.send(close);
}

void CoordinatorRun::on_done(v1::EpisodeDone&& done) {
  const uint64_t sequence = done.sequence();
  if (sequence >= episodes_.size() || sequence >= sent_ || done_[sequence]) return;  // a repeat, or not ours
  done_[sequence] = true;
  ++finished_;
  closing_.latency_seconds.push_back(std::chrono::duration<double>(Clock::now() - sent_at_[sequence]).count());
  if (done.record().empty()) {
    spdlog::error("run {}: episode #{} ({}) came back without its record", options_.run_id, sequence, done.episode_id());
    ready_.push_back(lost_record(sequence, episodes_[sequence].id, done.error()));
    return;
  }
  ready_.push_back({sequence, episodes_[sequence].id, std::move(*done.mutable_error()), std::move(*done.mutable_record()),
                    std::move(*done.mutable_prediction())});
}

void CoordinatorRun::on_finished(v1::RunFinished&& run) {
  run_finished_ = true;
  closing_.episodes = run.episodes();
  closing_.errors = run.errors();
  closing_.ok = run.status().code() == v1::STATUS_CODE_OK;
  closing_.error = run.status().message();
  closing_.stage_requests = run.stage_requests();
  closing_.summary_md = std::move(*run.mutable_summary_md());
  if (!run.summary_json().empty()) {
    closing_.summary = nlohmann::json::parse(run.summary_json(), nullptr, false);
    if (closing_.summary.is_discarded()) {
      closing_.ok = false;
      closing_.error = "the coordinator's summary of run " + options_.run_id + " does not parse";
      closing_.summary = nlohmann::json::object();
    }
  }
  if (closing_.episodes != episodes_.size())
    spdlog::warn("the coordinator finished {} episodes of the {} submitted", closing_.episodes, episodes_.size());
}

}  // namespace travel
