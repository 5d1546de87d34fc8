#pragma once
// A run in this process: a pool of threads runs the loaded pipeline over the submitted
// episodes, each result scored and made into its record where it ran.
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include "common/eval/run_tally.hpp"
#include "common/pipeline/loaded_pipeline.hpp"
#include "common/run/run.hpp"

namespace travel {

class InProcessRun : public Run {
 public:
  // `threads` run episodes at once (0: one per core); `fields` go into summary.json beside the
  // summary. `loaded` outlives the run.
  InProcessRun(const LoadedPipeline& loaded, int threads, nlohmann::json fields = nlohmann::json::object());
  ~InProcessRun() override;

  void submit(std::vector<Episode> episodes) override;
  std::optional<RunRecord> next(std::chrono::milliseconds timeout) override;
  void wake() override;
  [[nodiscard]] uint64_t unfinished() const override;
  RunClosing close() override;

 private:
  void work();

  const LoadedPipeline& loaded_;
  nlohmann::json fields_;
  const std::chrono::steady_clock::time_point opened_ = std::chrono::steady_clock::now();
  mutable std::mutex mutex_;
  std::condition_variable work_ready_, record_ready_;
  std::deque<std::pair<uint64_t, Episode>> queue_;
  std::deque<RunRecord> records_;
  std::exception_ptr failure_;
  RunTally tally_;
  std::vector<double> latency_seconds_;
  uint64_t submitted_ = 0, taken_ = 0;
  bool woken_ = false, stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace travel
