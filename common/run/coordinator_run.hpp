#pragma once
// A run through running services: the client half of the run protocol (proto/travel/v1/run.proto).
// The episodes go out in order while fewer than the coordinator's window are unfinished; each
// EpisodeDone brings the episode's record, each sequence counting once whatever the
// coordinator repeats. A coordinator restarted meanwhile is waited for: the run is opened
// again and the episodes without an EpisodeDone, and the close, are sent again (the
// coordinator's journal and the evaluator have the rest). Used from one thread; wake() from any.
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "common/core/error.hpp"
#include "common/net/curve.hpp"
#include "common/run/coordinator_connection.hpp"
#include "common/run/run.hpp"

namespace travel {

struct CoordinatorRunOptions {
  std::string run_id;  // empty: default_run_id()
  // Where the evaluator also writes the run's files, a path on its host; empty: only here.
  std::string evaluator_out_dir;
  std::string split;  // descriptive: the evaluator writes it into summary.json
  bool repeated_ids = false;  // a serving run: episode ids are the callers' and may repeat
  // With episodes unfinished, the coordinator may stay silent this long (no answer, no finished
  // episode) before the run fails as unreachable.
  std::chrono::milliseconds silence_timeout{60000};
  size_t batch = 16;  // episodes per EpisodeBatch message, at most
  net::CurveSecurity security;  // this client's key pair and the coordinator's public key, or plain
};

// <host>-<pid>-<unix ms>: unique enough for runs that share a coordinator.
std::string default_run_id();

class CoordinatorRun : public Run {
 public:
  // Connects and opens the run. Throws travel::Error naming the endpoint when the coordinator
  // cannot be reached, stays silent past the timeout or rejects the run.
  CoordinatorRun(const std::string& coordinator, CoordinatorRunOptions options);

  void submit(std::vector<Episode> episodes) override;
  std::optional<RunRecord> next(std::chrono::milliseconds timeout) override;
  void wake() override { connection_.wake(); }
  [[nodiscard]] uint64_t unfinished() const override { return episodes_.size() - taken_; }
  RunClosing close() override;

 private:
  using Clock = CoordinatorConnection::Clock;
  // Handles what the connection brings by `deadline`; false when nothing came.
  bool pump(Clock::time_point deadline);
  Error silent() const;  // the coordinator said nothing for the silence timeout
  void open();
  void on_accepted(const v1::RunAccepted& accepted);
  void stream();
  void send_batch(size_t first, size_t end, bool first_time);
  void send_close();
  void on_done(v1::EpisodeDone&& done);
  void on_finished(v1::RunFinished&& finished);

  CoordinatorConnection connection_;
  CoordinatorRunOptions options_;
  std::vector<Episode> episodes_;  // by sequence
  std::vector<bool> done_;
  std::vector<Clock::time_point> sent_at_;
  std::deque<RunRecord> ready_;  // finished, not yet taken
  const Clock::time_point opened_ = Clock::now();
  Clock::time_point last_heard_ = Clock::now();
  RunClosing closing_;
  uint64_t window_ = 0;
  size_t sent_ = 0, finished_ = 0, taken_ = 0;
  bool accepted_ = false, accepted_once_ = false, closing_asked_ = false, close_sent_ = false, run_finished_ = false;
  std::optional<Clock::time_point> lost_at_;
};

}  // namespace travel
