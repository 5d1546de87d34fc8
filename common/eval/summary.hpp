#pragma once
// Aggregates episode results into the paper's table (mean and standard deviation over the
// tie-break repeats) and the standard R2R metrics.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <optional>

#include "common/eval/retrieval_precision.hpp"
#include "common/pipeline/episode_result.hpp"

namespace travel {

struct MetricSummary {
  int episodes = 0;     // scored: completed, and failed ones as the agent that never moved
  int unreachable = 0;  // reference path not wholly on the planning map
  double hypothesis_accuracy = 0;
  double ndtw = 0, ndtw_std = 0;          // mean over repeats of the episode mean; std over repeats
  double accuracy = 0, accuracy_std = 0;  // share with nDTW above the threshold
  double sr = 0, spl = 0, ne = 0, osr = 0, sdtw = 0, cls = 0, tl = 0;  // mean over episodes and repeats
  double exact_goal = 0;  // share stopping at the reference's goal viewpoint itself, likewise
  // REVERIE (PathMetrics::object_goal): sr, osr, spl and sdtw are by the target's visibility,
  // and remote grounding success and its SPL are scored, likewise.
  bool object_goal = false;
  double rgs = 0, rgspl = 0;
};

// What the episodes' model calls cost, summed over every episode (errors included: their
// calls were made too), and the grounding counts (EpisodeResult).
struct UsageSummary {
  int episodes = 0;
  int landmark_fallbacks = 0;  // episodes whose landmarks the embedded fallback gave
  int64_t grounding_cells_naive = 0;
  int64_t grounding_nodes = 0;
  int64_t grounding_calls = 0;
  EpisodeUsage model;  // the model counts by stage
};

struct Summary {
  int episodes = 0;  // submitted
  int errors = 0;
  int unscored = 0;        // in no metric: without a reference, or failed where their scan or path could not be read
  int reference_free = 0;  // of them, the episodes without a reference (navigated, ok or not)
  int repeats = 0;
  // Over every submitted episode, a failed one scored as the agent that never moved: the
  // field's reading, which a broken run cannot flatter.
  MetricSummary overall;
  std::map<std::string, MetricSummary> per_scan;
  MetricSummary overall_completed;  // over the episodes without error only
  UsageSummary usage;
  std::map<std::string, UsageSummary> usage_per_scan;
  // What each scan's observations lack (ObservationCoverage::gaps); set by the run, not by
  // summarize(), from the data root.
  std::map<std::string, std::vector<std::string>> observations_missing;
  // The paper's Table 1 (precision_of_results); set by the run, which has the data root.
  std::optional<RetrievalPrecision> retrieval_precision;
};

Summary summarize(const std::vector<EpisodeResult>& results, int repeats, double success_ndtw);

// A run of REVERIE episodes has "task": "reverie" and rgs / rgspl beside each group's metrics.
// Besides the metrics: `usage` (the model counts of all stages, landmark_fallbacks,
// grounding_cells_naive, grounding_nodes, grounding_calls, `stages` and `per_scan`), and
// grounding_cells_naive / grounding_calls under `overall` and each `per_scan.<scan>` too.
nlohmann::json summary_to_json(const Summary& summary);
// The paper's Table 2 layout (per scan and average, percent), then the standard R2R metrics.
std::string summary_to_markdown(const Summary& summary);

// "scan X lacks captions; scan Y lacks objects at 3 of 117 viewpoints": empty when nothing is missing.
std::string observations_missing_line(const std::map<std::string, std::vector<std::string>>& missing);

// "N of M episodes failed; ...", what a run says first when any episode failed; the second from
// a summary.json's numbers.
std::string failures_line(const Summary& summary);
// `unreadable`: failed episodes whose scan or path could not be read (unscored less reference_free).
std::string failures_line(int errors, int episodes, int unreadable, double sr, double sr_completed);

}  // namespace travel
