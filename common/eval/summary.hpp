#pragma once
// Aggregates episode results into the paper's table (mean and standard deviation over the
// tie-break repeats) and the standard R2R metrics.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/domain/episode_result.hpp"
#include "common/domain/run_summary.hpp"

namespace travel {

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
