#pragma once
// What `travel run`, `travel demo` and `travel eval` share with `travel report`: the
// `--plots` / `--ids` options and the report of a run.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace travel::cli {

struct ReportSelection {
  std::string plots = "all";     // all | failures | ids | none
  std::vector<std::string> ids;  // for --plots ids
};

// --plots and --ids.
void add_plot_options(CLI::App& command, ReportSelection& selection);

// Writes DIR/index.html and DIR/plots/ for the run in `run_dir`; logs where it went.
void write_report_for_run(const std::filesystem::path& run_dir, const std::filesystem::path& report_dir,
                          const std::optional<std::filesystem::path>& data_root, const ReportSelection& selection);

}  // namespace travel::cli
