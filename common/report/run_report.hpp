#pragma once
// Builds a run's report from its output directory (episodes.jsonl, summary.json) and the data
// root's navigation graphs: DIR/index.html and DIR/plots/<episode>.png.
#include <filesystem>
#include <optional>
#include <set>
#include <string>

namespace travel::report {

enum class PlotSelection { kAll, kFailures, kIds, kNone };
PlotSelection parse_plot_selection(const std::string& text);  // all | failures | ids | none

struct ReportOptions {
  std::filesystem::path run_dir;                   // a run's --out
  std::filesystem::path out_dir;                   // where index.html and plots/ go
  std::optional<std::filesystem::path> data_root;  // default: summary.json's data_root
  PlotSelection plots = PlotSelection::kAll;
  std::set<std::string> ids;  // for kIds
  bool progress = true;       // a progress line on stderr while plotting
};

struct ReportWritten {
  std::filesystem::path index;
  int episodes = 0, plots = 0;
};

// Throws travel::Error naming the file or option at fault (a missing run file, an unknown id).
ReportWritten write_run_report(const ReportOptions& options);

// An episode id as a file name: characters other than letters, digits, '-', '_' and '.' become '_'.
std::string plot_file_name(const std::string& episode_id);

}  // namespace travel::report
