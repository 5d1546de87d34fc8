#pragma once
// What every command that runs a set of episodes does with a Run: submit them, take each
// record as it finishes into the run's files, show progress, close; then say how it went.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/eval/run_files.hpp"
#include "common/run/run.hpp"

namespace travel {

struct DrivenRun {
  RunClosing closing;
  std::vector<std::pair<std::string, std::string>> failed;  // episode id, error
};

// `files`, when given, takes every record; the caller finishes it with the summary.
DrivenRun drive_run(Run& run, std::vector<Episode> episodes, RunFiles* files, const std::string& progress_label);

// summary.json's timing block: timing_json over the run's latencies and its run_seconds; through
// the services also requests_per_episode (to the stages, and the one to the evaluator).
nlohmann::json run_timing(const RunClosing& closing, double wall_seconds, bool through_services);

// "21 episodes (0 errors): nDTW 45.2, accuracy 14.3, SR 19.0, SPL 17.5 -> OUT"; when any
// episode failed, the line that says so and what it did to SR first.
std::string describe(const RunClosing& closing, const std::string& where);

// Logs the failed episodes (20 at most) and a summary not made, prints describe() on stdout;
// the exit status: 0 every submitted episode ok, else 1.
int report_run(const DrivenRun& run, size_t submitted, const std::string& where);

}  // namespace travel
