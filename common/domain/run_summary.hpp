#pragma once
// What a run's episodes add up to: the paper's tables and the standard metrics, over every
// submitted episode and per scan, and what their model calls cost (made by
// common/eval/summary.hpp's summarize).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/domain/episode_usage.hpp"

namespace travel {

// The paper's Table 1 (common/eval/retrieval_precision.hpp): mean Precision@k of last-landmark
// retrieval over distinct (scan, last landmark) pairs.
struct RetrievalPrecision {
  int pairs = 0;
  double near_goal = 0;  // mean over pairs
  double by_name = 0;
};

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

}  // namespace travel
