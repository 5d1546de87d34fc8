#pragma once
// `travel report`: the HTML report and bird's-eye-view plots of an existing run, and the
// `--report DIR` / `--plots` / `--ids` options `travel run` and `travel demo` share with it.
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

struct ReportArguments {
  std::filesystem::path run;                  // a run's --out
  std::optional<std::filesystem::path> out;   // default: <run>/report
  std::optional<std::filesystem::path> data;  // default: the run's summary.json data_root
  ReportSelection selection;
};

// --plots and --ids.
void add_plot_options(CLI::App& command, ReportSelection& selection);
void add_report_options(CLI::App& command, ReportArguments& args);
int report_command(const ReportArguments& args);

// Writes DIR/index.html and DIR/plots/ for the run in `run_dir`; logs where it went.
void write_report_for_run(const std::filesystem::path& run_dir, const std::filesystem::path& report_dir,
                          const std::optional<std::filesystem::path>& data_root, const ReportSelection& selection);

}  // namespace travel::cli
