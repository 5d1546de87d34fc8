// `travel submit`: the client of the service pipeline (common/run/coordinator_run.hpp). Opens a
// run at the coordinator, streams the episodes in, writes each finished episode's record into
// --out on this host as it comes (a progress bar on a terminal, plain lines otherwise), closes
// the run and writes its summary. A coordinator that is restarted meanwhile is waited for.
// Exit status: 0 all episodes ok, 1 some ended in error (or the summary could not be made), 2
// usage or connection problems (a coordinator silent, or gone, for --timeout-s).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common/core/error.hpp"
#include "common/core/option_text.hpp"
#include "common/env/data_root.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/env/task.hpp"
#include "common/eval/run_files.hpp"
#include "common/net/security_flags.hpp"
#include "common/run/coordinator_run.hpp"
#include "common/run/run_driver.hpp"

namespace travel::cli {

namespace {

struct SubmitArguments {
  std::string coordinator;
  std::optional<std::filesystem::path> episodes;  // an R2R JSON file
  std::optional<std::filesystem::path> data;      // or a data root and a split
  std::string split = "val_seen";
  std::optional<std::string> task;  // r2r | reverie; unset: --data reads R2R, --episodes tells by its fields
  std::vector<std::string> scans;
  std::filesystem::path out = "out/run";
  std::optional<std::string> evaluator_out;  // the evaluator also writes the run there, on its host
  std::string run_id;  // empty: <host>-<pid>-<unix ms>
  int timeout_s = 60;
  net::SecurityFlags security;  // CURVE to a coordinator off loopback
};

int submit_command(const SubmitArguments& args) {
  if (!args.episodes && !args.data) throw Error("travel submit needs --episodes FILE or --data DIR (with --split NAME)");
  std::optional<Task> task;
  if (args.task) task = parse_task(*args.task);
  const std::filesystem::path file =
      args.episodes ? *args.episodes : DataRoot(*args.data).split(args.split, task.value_or(Task::kR2R));
  const std::set<std::string> scans(args.scans.begin(), args.scans.end());
  const auto episodes = load_r2r_episodes(file, scans, task);
  if (episodes.empty()) throw Error("no episodes in " + file.string() + " for the selected scans");
  spdlog::info("submitting {} episodes from {} to {}", episodes.size(), file.string(), args.coordinator);
  CoordinatorRunOptions options{.run_id = args.run_id,
                                .evaluator_out_dir = args.evaluator_out.value_or(""),
                                .split = args.data ? args.split : "",
                                .silence_timeout = std::chrono::seconds(args.timeout_s),
                                .security = net::resolve_security({}, args.security, {.connects = true})};
  RunFiles files(std::filesystem::absolute(args.out));
  CoordinatorRun run(args.coordinator, std::move(options));
  DrivenRun driven = drive_run(run, episodes, &files, "travel submit");
  const auto timing = run_timing(driven.closing, driven.closing.run_seconds, /*through_services=*/true);
  driven.closing.summary["timing"] = timing;
  if (!driven.closing.ok) driven.closing.summary["error"] = driven.closing.error;
  files.finish(driven.closing.summary, driven.closing.summary_md);
  spdlog::info("{:.1f} episodes/s, latency p50 {:.0f} ms, p99 {:.0f} ms, {:.2f} stage requests per episode",
               timing["episodes_per_second"].get<double>(), timing["latency_ms_p50"].get<double>(),
               timing["latency_ms_p99"].get<double>(), timing["requests_per_episode"]["stage"].get<double>());
  if (driven.closing.reconnects > 0) {
    double longest = 0;
    for (double r : driven.closing.recovery_seconds) longest = std::max(longest, r);
    spdlog::info("coordinator restarts survived: {} ({} episodes sent again, longest recovery {:.2f} s)",
                 driven.closing.reconnects, driven.closing.resubmitted, longest);
  }
  return report_run(driven, episodes.size(), files.dir().string());
}

}  // namespace

CommandAction add_submit_command(CLI::App& command) {
  const auto args = std::make_shared<SubmitArguments>();
  command.add_option("--coordinator", args->coordinator, "coordinator endpoint, e.g. tcp://127.0.0.1:5556 (see travel-launch's 'ready' line)")
      ->required();
  auto* episodes = command.add_option("--episodes", args->episodes, "R2R JSON file of the episodes to run");
  auto* data = command.add_option("--data", args->data, "data root with r2r/R2R_<split>.json (instead of --episodes)");
  episodes->excludes(data);
  command.add_option("--split", args->split, travel::option_text::kSplit)->capture_default_str();
  command.add_option("--task", args->task,
                     "r2r | reverie: the task of the episodes (default: --data reads R2R; an --episodes file's "
                     "fields tell: entries with objId are REVERIE's)")
      ->check(CLI::IsMember({"r2r", "reverie"}));
  command.add_option("--scans", args->scans, travel::option_text::kScans)->delimiter(',');
  command.add_option("--out", args->out,
                     "where episodes.jsonl, predictions.json, summary.json and summary.md go, on this host")
      ->capture_default_str();
  command.add_option("--evaluator-out", args->evaluator_out,
                     "the evaluator also writes the run's files into this directory of its own host");
  command.add_option("--run-id", args->run_id, "name of the run at the coordinator (default: host-pid-time)");
  command.add_option("--timeout-s", args->timeout_s, "fail when the coordinator stays silent this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  net::add_security_flags(command, args->security, {.connects = true});
  return [args] { return submit_command(*args); };
}

}  // namespace travel::cli
