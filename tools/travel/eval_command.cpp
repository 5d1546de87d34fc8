// `travel eval`: scores any agent's trajectories (the R2R results format, or this project's
// episodes.jsonl) on a split with the same metrics, summary.json, summary.md (and, with
// --report, the HTML report) as a run.
#include <spdlog/spdlog.h>

#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common/core/cache_file.hpp"
#include "common/core/error.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/env/task.hpp"
#include "common/eval/run_files.hpp"
#include "common/eval/run_tally.hpp"
#include "common/eval/summary.hpp"
#include "common/eval/trajectory_scoring.hpp"
#include "report_command.hpp"

namespace travel::cli {

namespace {

struct EvalArguments {
  std::filesystem::path predictions;
  std::filesystem::path data = "../shared/data";
  std::string split = "val_seen";
  std::string task = "r2r";  // r2r | reverie
  std::vector<std::string> scans;
  std::filesystem::path out;
  std::optional<std::filesystem::path> report;
  ReportSelection report_selection;
  bool ignore_unknown = false;
};

// 0: every episode had a trajectory; 1: some were missing (scored as never moved); 2: an
// instr_id that is no episode of the split (without --ignore-unknown), or a file that cannot be read.
int eval_command(const EvalArguments& args) {
  const DataRoot root(args.data);
  const std::set<std::string> scans(args.scans.begin(), args.scans.end());
  const Task task = parse_task(args.task);
  const auto split_file = root.split(args.split, task);
  const auto episodes = load_r2r_episodes(split_file, scans, task);
  if (episodes.empty()) throw Error("no episodes in " + split_file.string() + " for the selected scans");
  const auto trajectories = read_trajectories(args.predictions);
  const World world(root, MapKind::kConnectivity, {.cache_dir = default_cache_dir()});
  MethodOptions options;
  const ScoredTrajectories scored = score_trajectories(world, episodes, trajectories, options);
  if (!scored.unknown.empty() && !args.ignore_unknown) {
    spdlog::error("{} names {} instr_id(s) that are no episode of {}{}: {}{} (--ignore-unknown scores it anyway)",
                  args.predictions.string(), scored.unknown.size(), args.split, scans.empty() ? "" : " on those scans",
                  scored.unknown.front(), scored.unknown.size() > 1 ? ", ..." : "");
    return 2;
  }
  const Summary summary = summarize(scored.results, 1, options.success_ndtw);
  nlohmann::json extra{{"mode", "eval"},
                       {"split", args.split},
                       {"predictions", std::filesystem::absolute(args.predictions).string()},
                       {"data_root", std::filesystem::absolute(args.data).string()},
                       {"missing", scored.missing},
                       {"unknown", scored.unknown}};
  RunFiles files(args.out);
  for (size_t i = 0; i < scored.results.size(); ++i) files.add(make_run_record(world, scored.results[i], i));
  files.finish(summary_document(summary, extra), summary_to_markdown(summary));
  if (summary.errors > 0) spdlog::warn("{}", failures_line(summary));
  spdlog::info("{} episodes ({} errors, {} without a trajectory): nDTW {:.1f}, SR {:.1f}, SPL {:.1f} -> {}",
               summary.episodes, summary.errors, scored.missing.size(), 100 * summary.overall.ndtw,
               100 * summary.overall.sr, 100 * summary.overall.spl, args.out.string());
  for (const auto& r : scored.results)
    if (!r.ok()) spdlog::warn("episode {}: {}", r.episode.id, r.error);
  if (args.report) write_report_for_run(args.out, *args.report, args.data, args.report_selection);
  return scored.missing.empty() ? 0 : 1;
}

}  // namespace

CommandAction add_eval_command(CLI::App& command) {
  const auto args = std::make_shared<EvalArguments>();
  command.add_option("--predictions", args->predictions,
                     "results file: the R2R format ([{\"instr_id\", \"trajectory\": [[viewpoint, heading, elevation], ...]}]) "
                     "or a run's episodes.jsonl")
      ->required();
  command.add_option("--data", args->data, "data root (mp3d/connectivity/, r2r/R2R_<split>.json)")->capture_default_str();
  command.add_option("--split", args->split, "reads r2r/R2R_<split>.json (--task reverie: reverie/REVERIE_<split>.json)")
      ->capture_default_str();
  command.add_option("--task", args->task,
                     "r2r | reverie: REVERIE scores success by the target's visibility from the stop, and each "
                     "entry's predObjId (remote grounding)")
      ->check(CLI::IsMember({"r2r", "reverie"}))
      ->capture_default_str();
  command.add_option("--scans", args->scans, "only these scans (comma separated)")->delimiter(',');
  command.add_option("--out", args->out, "where episodes.jsonl, summary.json, summary.md and predictions.json go")->required();
  command.add_option("--report", args->report, "also write the HTML report here");
  add_plot_options(command, args->report_selection);
  command.add_flag("--ignore-unknown", args->ignore_unknown, "score the file even when it names instr_ids the split lacks");
  return [args] { return eval_command(*args); };
}

}  // namespace travel::cli
