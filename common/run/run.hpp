#pragma once
// A run: episodes go in, each finished episode's record comes out as it finishes (its full
// episodes.jsonl line and predictions.json entry), and the close gives the summary. One
// implementation runs the pipeline in this process (in_process_run.hpp), one asks running
// services through their coordinator (coordinator_run.hpp); every command is a caller of one
// of them, and one sink (common/eval/run_files.hpp) writes what either gives.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/domain/episode.hpp"
#include "common/eval/run_record.hpp"

namespace travel {

// What a run's close gives, and what its client saw of it.
struct RunClosing {
  bool ok = true;         // false: the summary could not be made (`error` says why)
  std::string error;
  nlohmann::json summary = nlohmann::json::object();  // summary.json's document
  std::string summary_md;
  uint64_t episodes = 0, errors = 0;
  // Per finished episode, in finishing order: in this process its processing time, through the
  // services the time from sending it to its record.
  std::vector<double> latency_seconds;
  double run_seconds = 0;       // from the open to the close's answer
  uint64_t stage_requests = 0;  // through the services: requests to the stage services
  // Through the services: coordinator restarts survived, episodes sent again, and per restart
  // the seconds from losing the connection to the run being accepted again.
  uint64_t reconnects = 0, resubmitted = 0;
  std::vector<double> recovery_seconds;
};

class Run {
 public:
  virtual ~Run() = default;

  // Queues episodes; their sequence numbers follow the ones submitted before.
  virtual void submit(std::vector<Episode> episodes) = 0;
  // The next finished episode's record, in the order they finish; nullopt when none finished
  // within `timeout` or wake() was called. Throws travel::Error when the run cannot go on
  // (through the services: a coordinator gone or silent for good).
  virtual std::optional<RunRecord> next(std::chrono::milliseconds timeout) = 0;
  // Makes a next() waiting on another thread return; safe from any thread.
  virtual void wake() = 0;
  // Submitted and not yet given out by next().
  [[nodiscard]] virtual uint64_t unfinished() const = 0;
  // After every record was taken: the summary.
  virtual RunClosing close() = 0;
};

}  // namespace travel
