#pragma once
// One long-lived run that answers single episodes for many threads at once (travel serve,
// travel navigate): each caller's episode joins the run and the caller gets its record back.
// One thread of its own drives the run, so a run through the services keeps one connection and
// one open run for every request. The run is opened on the first episode, closed and opened
// anew after `episodes_per_run` (so that its journals stay small), and opened anew after a
// failure, which fails only the episodes then unfinished.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/run/run.hpp"

namespace travel {

class SharedRun {
 public:
  using Opener = std::function<std::unique_ptr<Run>()>;
  explicit SharedRun(Opener open, uint64_t episodes_per_run = 10000);
  ~SharedRun();  // closes the run when nothing is unfinished
  SharedRun(const SharedRun&) = delete;
  SharedRun& operator=(const SharedRun&) = delete;

  // Safe from any thread. Throws travel::Error when the run could not be opened or failed
  // before the episode finished.
  RunRecord run_one(Episode episode);

 private:
  void drive();
  void fail_unfinished(const std::string& why);

  Opener open_;
  const uint64_t episodes_per_run_;
  std::mutex mutex_;
  std::condition_variable incoming_ready_, answered_;
  std::vector<std::pair<uint64_t, Episode>> incoming_;  // ticket, episode
  std::map<uint64_t, RunRecord> answers_;                // by ticket
  std::map<uint64_t, std::string> failures_;             // by ticket
  std::unique_ptr<Run> run_;                             // swapped under mutex_, used by drive()
  std::map<uint64_t, uint64_t> ticket_of_;               // the run's sequence -> ticket
  uint64_t next_ticket_ = 0, submitted_in_run_ = 0;
  bool stopping_ = false;
  std::thread driver_;
};

}  // namespace travel
