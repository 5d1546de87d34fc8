#include "common/run/in_process_run.hpp"

#include <algorithm>

#include "common/core/error.hpp"
#include "common/eval/summary.hpp"
#include "common/pipeline/run_episodes.hpp"

namespace travel {

InProcessRun::InProcessRun(const LoadedPipeline& loaded, int threads, nlohmann::json fields)
    : loaded_(loaded), fields_(std::move(fields)), tally_(loaded.world(), loaded.method()) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int t = 0; t < threads; ++t) workers_.emplace_back([this] { work(); });
}

InProcessRun::~InProcessRun() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (auto& worker : workers_) worker.join();
}

void InProcessRun::submit(std::vector<Episode> episodes) {
  {
    std::lock_guard lock(mutex_);
    for (auto& episode : episodes) queue_.emplace_back(submitted_++, std::move(episode));
  }
  work_ready_.notify_all();
}

void InProcessRun::work() {
  while (true) {
    std::pair<uint64_t, Episode> job;
    {
      std::unique_lock lock(mutex_);
      work_ready_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    const auto start = std::chrono::steady_clock::now();
    try {
      EpisodeResult result = run_metered(loaded_.pipeline(), job.second);
      RunRecord record = make_run_record(loaded_.world(), result, job.first);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::lock_guard lock(mutex_);
      tally_.add(job.first, std::move(result));
      latency_seconds_.push_back(seconds);
      records_.push_back(std::move(record));
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!failure_) failure_ = std::current_exception();
    }
    record_ready_.notify_all();
  }
}

std::optional<RunRecord> InProcessRun::next(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  record_ready_.wait_for(lock, timeout, [this] { return woken_ || failure_ || !records_.empty(); });
  woken_ = false;
  if (failure_) std::rethrow_exception(failure_);
  if (records_.empty()) return std::nullopt;
  RunRecord record = std::move(records_.front());
  records_.pop_front();
  ++taken_;
  return record;
}

void InProcessRun::wake() {
  {
    std::lock_guard lock(mutex_);
    woken_ = true;
  }
  record_ready_.notify_all();
}

uint64_t InProcessRun::unfinished() const {
  std::lock_guard lock(mutex_);
  return submitted_ - taken_;
}

RunClosing InProcessRun::close() {
  std::lock_guard lock(mutex_);
  if (submitted_ != taken_)
    throw Error("the run closes with " + std::to_string(submitted_ - taken_) + " of its episodes not taken");
  RunClosing closing;
  const Summary summary = tally_.summary();
  closing.summary = summary_document(summary, fields_);
  closing.summary_md = summary_to_markdown(summary);
  closing.episodes = static_cast<uint64_t>(summary.episodes);
  closing.errors = static_cast<uint64_t>(summary.errors);
  closing.latency_seconds = latency_seconds_;
  closing.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_).count();
  return closing;
}

}  // namespace travel
