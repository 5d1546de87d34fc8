// `travel report`: the HTML report and bird's-eye-view plots of an existing run.
#include "report_command.hpp"

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "common/core/error.hpp"
#include "common/report/run_report.hpp"

namespace travel::cli {

void add_plot_options(CLI::App& command, ReportSelection& selection) {
  command.add_option("--plots", selection.plots,
                     "episodes plotted in the report: all | failures (SR 0 or error) | ids (those of --ids) | none")
      ->check(CLI::IsMember({"all", "failures", "ids", "none"}))
      ->capture_default_str();
  command.add_option("--ids", selection.ids, "episode ids to plot with --plots ids (comma separated)")->delimiter(',');
}

void write_report_for_run(const std::filesystem::path& run_dir, const std::filesystem::path& report_dir,
                          const std::optional<std::filesystem::path>& data_root, const ReportSelection& selection) {
  report::ReportOptions options;
  options.run_dir = run_dir;
  options.out_dir = report_dir;
  options.data_root = data_root;
  options.plots = report::parse_plot_selection(selection.plots);
  options.ids.insert(selection.ids.begin(), selection.ids.end());
  if (options.plots == report::PlotSelection::kIds && options.ids.empty())
    throw Error("--plots ids needs the episode ids: --ids ID1,ID2");
  if (options.plots != report::PlotSelection::kIds && !options.ids.empty())
    options.plots = report::PlotSelection::kIds;  // --ids alone means those
  const auto written = report::write_run_report(options);
  spdlog::info("report of {} episodes ({} plots): {}", written.episodes, written.plots,
               std::filesystem::absolute(written.index).string());
}

namespace {

struct ReportArguments {
  std::filesystem::path run;                  // a run's --out
  std::optional<std::filesystem::path> out;   // default: <run>/report
  std::optional<std::filesystem::path> data;  // default: the run's summary.json data_root
  ReportSelection selection;
};

}  // namespace

CommandAction add_report_command(CLI::App& command) {
  const auto args = std::make_shared<ReportArguments>();
  command.add_option("--run", args->run, "a run's output directory (travel run --out): episodes.jsonl, summary.json")
      ->required();
  command.add_option("--out", args->out, "where index.html and plots/ go (default: <run>/report)");
  command.add_option("--data", args->data, "data root with mp3d/connectivity/ (default: the run's, from its summary.json)");
  add_plot_options(command, args->selection);
  return [args] {
    write_report_for_run(args->run, args->out.value_or(args->run / "report"), args->data, args->selection);
    return 0;
  };
}

}  // namespace travel::cli
