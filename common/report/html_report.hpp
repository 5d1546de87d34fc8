#pragma once
// The run's report as one static HTML page (inline CSS and JS, nothing fetched): the summary
// in the paper's Table 2 layout, the standard R2R metrics per scan, and one row per episode
// with its instruction, landmarks, retrieved goals, grounding matrix, metrics and plot, which
// the page sorts and filters by scan and outcome.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/report/episode_record.hpp"

namespace travel::report {

struct HtmlReportInput {
  std::string run;                            // what the page is the report of (the run's directory)
  nlohmann::json summary;                     // the run's summary.json
  std::vector<EpisodeRecord> episodes;
  std::map<std::string, std::string> plots;   // episode id -> image path relative to the page
  std::string plots_note;                     // why some episodes have no plot, e.g. "--plots failures"
};

std::string render_html_report(const HtmlReportInput& input);

}  // namespace travel::report
