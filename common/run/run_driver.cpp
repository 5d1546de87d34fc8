#include "common/run/run_driver.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>

#include "common/core/progress.hpp"
#include "common/eval/observations_missing.hpp"
#include "common/eval/summary.hpp"
#include "common/eval/timing.hpp"

namespace travel {

DrivenRun drive_run(Run& run, std::vector<Episode> episodes, RunFiles* files, const std::string& progress_label) {
  const size_t total = episodes.size();
  Progress progress(progress_label, total);
  DrivenRun driven;
  run.submit(std::move(episodes));
  for (size_t taken = 0; taken < total;) {
    auto record = run.next(std::chrono::seconds(1));
    if (!record) continue;
    ++taken;
    if (!record->error.empty()) driven.failed.emplace_back(record->episode_id, record->error);
    if (files) files->add(std::move(*record));
    progress.update(taken, driven.failed.size());
  }
  progress.finish();
  driven.closing = run.close();
  return driven;
}

nlohmann::json run_timing(const RunClosing& closing, double wall_seconds, bool through_services) {
  nlohmann::json timing = timing_json(wall_seconds, closing.latency_seconds.size(), closing.latency_seconds);
  timing["run_seconds"] = closing.run_seconds;
  if (through_services) {
    const double episodes = static_cast<double>(std::max<uint64_t>(1, closing.episodes));
    const double evaluator = closing.episodes ? 1.0 : 0.0;
    timing["requests_per_episode"] = {{"stage", static_cast<double>(closing.stage_requests) / episodes},
                                      {"evaluator", evaluator},
                                      {"total", static_cast<double>(closing.stage_requests) / episodes + evaluator}};
  }
  return timing;
}

std::string describe(const RunClosing& closing, const std::string& where) {
  std::string metrics, failures;
  try {
    const auto& summary = closing.summary;
    const auto& o = summary.at("overall");
    metrics = fmt::format(": nDTW {:.1f}, accuracy {:.1f}, SR {:.1f}, SPL {:.1f}", 100 * o.value("ndtw", 0.0),
                          100 * o.value("accuracy", 0.0), 100 * o.value("sr", 0.0), 100 * o.value("spl", 0.0));
    if (closing.errors > 0 && summary.contains("overall_completed"))
      failures = failures_line(static_cast<int>(closing.errors), static_cast<int>(closing.episodes),
                               summary.value("unscored", 0) - summary.value("reference_free", 0), o.value("sr", 0.0),
                               summary["overall_completed"].value("sr", 0.0)) +
                 "\n";
    if (const auto missing = summary.value("observations_missing", ObservationsMissing{}); !missing.empty())
      failures += "observations missing: " + observations_missing_line(missing) + "\n";
  } catch (const std::exception&) {
    metrics = " (no summary)";
  }
  return failures + fmt::format("{} episodes ({} errors){} -> {}", closing.episodes, closing.errors, metrics, where);
}

int report_run(const DrivenRun& run, size_t submitted, const std::string& where) {
  for (size_t i = 0; i < run.failed.size() && i < 20; ++i)
    spdlog::warn("episode {}: {}", run.failed[i].first, run.failed[i].second);
  if (run.failed.size() > 20) spdlog::warn("... and {} more episodes with errors", run.failed.size() - 20);
  if (!run.closing.ok) spdlog::error("{}", run.closing.error);
  std::cout << describe(run.closing, where) << std::endl;
  const bool all_ok =
      run.closing.ok && run.closing.errors == 0 && run.failed.empty() && run.closing.episodes == submitted;
  return all_ok ? 0 : 1;
}

}  // namespace travel
