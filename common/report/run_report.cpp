#include "common/report/run_report.hpp"

#include <fstream>
#include <map>
#include <memory>

#include "common/core/error.hpp"
#include "common/core/json_file.hpp"
#include "common/core/progress.hpp"
#include "common/env/data_root.hpp"
#include "common/report/bev_plot.hpp"
#include "common/report/html_report.hpp"

namespace travel::report {

PlotSelection parse_plot_selection(const std::string& text) {
  if (text == "all") return PlotSelection::kAll;
  if (text == "failures") return PlotSelection::kFailures;
  if (text == "ids") return PlotSelection::kIds;
  if (text == "none") return PlotSelection::kNone;
  throw Error("--plots is '" + text + "': expected all, failures, ids or none");
}

std::string plot_file_name(const std::string& id) {
  std::string name;
  for (const char c : id) name += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return (name.empty() || name[0] == '.' ? "_" + name : name) + ".png";
}

namespace {

struct ScanMap {
  NavGraph graph;
  FloorLevels levels;
};

std::filesystem::path resolve_data_root(const ReportOptions& options, const nlohmann::json& summary,
                                        const std::filesystem::path& summary_file) {
  if (options.data_root) return *options.data_root;
  if (summary.contains("data_root") && summary["data_root"].is_string()) return summary["data_root"].get<std::string>();
  throw Error(summary_file.string() + " names no data_root (a run from before reports): pass --data DIR");
}

bool wanted(const EpisodeRecord& e, const ReportOptions& options) {
  switch (options.plots) {
    case PlotSelection::kAll: return true;
    case PlotSelection::kFailures: return e.outcome() != "success";
    case PlotSelection::kIds: return options.ids.count(e.id) > 0;
    case PlotSelection::kNone: return false;
  }
  return false;
}

}  // namespace

ReportWritten write_run_report(const ReportOptions& options) {
  const auto summary_file = options.run_dir / "summary.json";
  const nlohmann::json summary = read_json_file(summary_file);
  HtmlReportInput input;
  input.run = std::filesystem::weakly_canonical(options.run_dir).string();
  input.summary = summary;
  input.episodes = read_episode_records(options.run_dir / "episodes.jsonl");
  if (options.plots == PlotSelection::kIds) {
    for (const auto& id : options.ids) {
      bool found = false;
      for (const auto& e : input.episodes) found = found || e.id == id;
      if (!found) throw Error("--ids names episode '" + id + "', which is not in " + (options.run_dir / "episodes.jsonl").string());
    }
  }
  input.plots_note = options.plots == PlotSelection::kFailures ? "plots of failures only"
                     : options.plots == PlotSelection::kIds    ? "plots of the listed ids only"
                     : options.plots == PlotSelection::kNone   ? "--plots none"
                                                               : "";

  std::error_code error;
  std::filesystem::create_directories(options.out_dir / "plots", error);
  if (error) throw Error("could not create " + (options.out_dir / "plots").string() + ": " + error.message());

  std::vector<const EpisodeRecord*> to_plot;
  for (const auto& e : input.episodes)
    if (wanted(e, options)) to_plot.push_back(&e);
  if (!to_plot.empty()) {
    const DataRoot root(resolve_data_root(options, summary, summary_file));
    std::map<std::string, std::unique_ptr<ScanMap>> maps;
    std::optional<Progress> progress;
    if (options.progress) progress.emplace("travel report: plots", to_plot.size());
    size_t done = 0;
    for (const EpisodeRecord* e : to_plot) {
      auto& map = maps[e->scan];
      if (!map) {
        auto graph = NavGraph::from_connectivity(root.connectivity(e->scan), e->scan);
        auto levels = find_floor_levels(graph);
        map = std::make_unique<ScanMap>(ScanMap{std::move(graph), std::move(levels)});
      }
      const std::string name = "plots/" + plot_file_name(e->id);
      plot_episode(*e, map->graph, map->levels).write_png((options.out_dir / name).string());
      input.plots[e->id] = name;
      if (progress) progress->update(++done);
    }
    if (progress) progress->finish();
  }

  const auto index = options.out_dir / "index.html";
  std::ofstream out(index, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("could not write " + index.string() + ": is the directory writable?");
  out << render_html_report(input);
  if (!out.flush()) throw Error("could not write " + index.string());
  return {index, static_cast<int>(input.episodes.size()), static_cast<int>(input.plots.size())};
}

}  // namespace travel::report
