// `travel run` and `travel demo`: TRAVEL on a split's episodes, in-process or through the
// services (--mode services); episodes.jsonl, summary.json, summary.md and, asked, the HTML report.
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "command_config.hpp"
#include "commands.hpp"
#include "common/backends/call_estimate.hpp"
#include "common/config/config.hpp"
#include "common/core/error.hpp"
#include "common/core/option_text.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/env/task.hpp"
#include "common/eval/run_files.hpp"
#include "common/net/security_flags.hpp"
#include "common/pipeline/loaded_pipeline.hpp"
#include "common/pipeline/run_options.hpp"
#include "common/run/coordinator_run.hpp"
#include "common/run/in_process_run.hpp"
#include "common/run/launched_services.hpp"
#include "common/run/run_driver.hpp"
#include "common/services/curve_config.hpp"
#include "report_command.hpp"

namespace travel::cli {

namespace {

// What `travel run` and `travel demo` take on the command line; each set field overrides the config.
struct RunArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;  // an observations overlay over the data root
  std::optional<std::string> split;
  std::string task = "r2r";  // r2r | reverie: the split's file and its scoring
  bool oracle_object_names = false;  // REVERIE: let the embedded backends read the objects' names
  std::vector<std::string> scans;
  std::optional<std::string> map;
  std::optional<int> threads;
  std::optional<uint64_t> seed;
  std::filesystem::path out;  // RunDefaults::out unless --out
  std::string mode = "in-process";
  bool estimate = false;  // print the upper bound of model calls and cost, run nothing
  std::optional<std::filesystem::path> report;  // write the HTML report and plots here
  bool report_by_default = false;                // travel demo: into <out>/report unless --report says
  ReportSelection report_selection;
};

// Episodes run at once in-process: the config's threads, else one per core, or, where a stage
// asks a model server, the services' window: those episodes wait on the model, not on a core.
int in_process_threads(const Config& config) {
  if (config.threads > 0) return config.threads;
  const bool rating = config.method.ranking == Ranking::kRating;
  if (asks_a_server(config.landmarks) || asks_a_server(config.retrieval) ||
      (rating ? asks_a_server(config.rating) : asks_a_server(config.grounding)))
    return config.services.window;
  return 0;
}

std::optional<std::filesystem::path> report_dir(const RunArguments& args) {
  if (args.report) return args.report;
  if (args.report_by_default) return args.out / "report";
  return std::nullopt;
}

Config effective_config(const RunArguments& args) {
  Config config = command_config(args.config, {args.data, args.observations, args.map});
  if (args.split) config.split = *args.split;
  if (!args.scans.empty()) config.scans = args.scans;
  if (args.threads) config.threads = *args.threads;
  if (args.seed) config.method.seed = *args.seed;
  if (args.task == "reverie") set_reverie_perception(config, args.oracle_object_names);
  if (args.oracle_object_names && args.task != "reverie")
    throw Error("--oracle-object-names is REVERIE's (--task reverie): R2R runs read the objects as their config says");
  return config;
}

// The summary.json fields of a REVERIE run: whether its perception read the objects' names.
void add_task_fields(const RunArguments& args, nlohmann::json& summary) {
  if (args.task == "reverie") summary["oracle_object_names"] = args.oracle_object_names;
}

void print_timing(const std::string& mode, const nlohmann::json& t) {
  std::string line = fmt::format("timing ({}): wall {:.2f} s, {:.1f} episodes/s, latency p50 {:.1f} ms, p99 {:.1f} ms",
                                 mode, t["wall_seconds"].get<double>(), t["episodes_per_second"].get<double>(),
                                 t["latency_ms_p50"].get<double>(), t["latency_ms_p99"].get<double>());
  if (t.contains("requests_per_episode"))
    line += fmt::format(", {:.2f} requests per episode ({:.2f} to the stages)",
                        t["requests_per_episode"]["total"].get<double>(), t["requests_per_episode"]["stage"].get<double>());
  spdlog::info("{}", line);
}

// The run's files from what the run gave, with the fields only this command knows.
int conclude(const RunArguments& args, const Config& config, DrivenRun& driven, RunFiles& files, size_t submitted,
             double seconds, nlohmann::json timing, const std::string& mode) {
  nlohmann::json& summary = driven.closing.summary;
  summary["wall_seconds"] = seconds;
  summary["timing"] = std::move(timing);
  add_task_fields(args, summary);
  if (!driven.closing.ok) summary["error"] = driven.closing.error;
  files.finish(summary, driven.closing.summary_md);
  print_timing(mode, summary["timing"]);
  if (const auto dir = report_dir(args)) write_report_for_run(args.out, *dir, config.data_root, args.report_selection);
  return report_run(driven, submitted, args.out.string());
}

// --mode services: the same episodes through the real service pipeline, every service started
// here for this run (LaunchedServices) and the run submitted as `travel submit` would.
int run_services(const RunArguments& args, const Config& config, const std::vector<Episode>& episodes) {
  const auto start = std::chrono::steady_clock::now();
  RunFiles files(args.out);
  DrivenRun driven;
  double startup_seconds = 0;
  {
    LaunchedServices services(config, std::filesystem::absolute(args.out) / "logs");
    startup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CoordinatorRun run(services.coordinator(),
                       {.run_id = "travel-run-" + std::to_string(::getpid()),
                        .evaluator_out_dir = "",
                        .split = config.split,
                        .silence_timeout = std::chrono::milliseconds(std::max(
                            60000, 2 * config.services.request_timeout_ms * std::max(1, config.services.request_retries))),
                        .security = net::resolve_security(curve_files(config.services.security), {}, {.connects = true})});
    driven = drive_run(run, episodes, &files, "travel run");
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info("services run of {} episodes took {:.2f} s (start-up and shut-down included)", episodes.size(), seconds);
  nlohmann::json timing = run_timing(driven.closing, seconds, /*through_services=*/true);
  timing["startup_seconds"] = startup_seconds;
  return conclude(args, config, driven, files, episodes.size(), seconds, std::move(timing), "services");
}

int print_estimate(const Config& config, const DataRoot& root, const std::vector<Episode>& episodes) {
  const World world(root, parse_map_kind(config.map), {.with_observations = false, .cache_dir = config.cache_dir});
  const CallEstimate estimate = estimate_calls(config, world, episodes);
  std::printf("upper bound for %d episodes of %s (map %s), asking nothing: every node grounded, no cache hits, every "
              "reply max_tokens long (common/backends/call_estimate.hpp)\n",
              estimate.episodes, config.split.c_str(), config.map.c_str());
  if (estimate.stages.empty()) {
    std::printf("no stage of this config asks a model server: 0 calls, $0\n");
    return 0;
  }
  std::printf("%-10s %12s %16s %18s %12s\n", "stage", "calls", "prompt tokens", "completion tokens", "USD");
  const auto row = [](const std::string& name, const StageEstimate& e) {
    std::printf("%-10s %12lld %16lld %18lld %12s\n", name.c_str(), static_cast<long long>(e.calls),
                static_cast<long long>(e.prompt_tokens), static_cast<long long>(e.completion_tokens),
                e.priced ? fmt::format("{:.2f}", e.cost_usd).c_str() : "not priced");
  };
  for (const auto& [stage, e] : estimate.stages) row(stage, e);
  row("total", estimate.total());
  if (estimate.skipped > 0)
    std::printf("%d episodes start off the planning map: they stay at the start, nothing grounded or rated\n",
                estimate.skipped);
  if (!estimate.total().priced) std::printf("set backends.<stage>.pricing {input_per_mtok, output_per_mtok} for a price\n");
  return 0;
}

int run_command(const RunArguments& args) {
  const Config config = effective_config(args);
  const DataRoot root = run_data_root(config);
  if (!std::filesystem::exists(root.root()))
    throw Error("data root " + root.root().string() + " does not exist: pass --data DIR (see README, 'Real R2R data')");
  const std::set<std::string> scans(config.scans.begin(), config.scans.end());
  const Task task = parse_task(args.task);
  const auto split_file = root.split(config.split, task);
  const auto episodes = load_r2r_episodes(split_file, scans, task);
  if (episodes.empty()) throw Error("no episodes in " + split_file.string() + " for the selected scans");
  spdlog::info("{} episodes from {} (map: {})", episodes.size(), split_file.string(), config.map);
  if (args.estimate) return print_estimate(config, root, episodes);
  if (args.mode == "services") return run_services(args, config, episodes);

  const auto start = std::chrono::steady_clock::now();
  RunFiles files(args.out);
  const LoadedPipeline loaded(config);
  nlohmann::json fields = run_summary_fields(config);
  fields.update(nlohmann::json{{"mode", args.mode}, {"split", config.split}});
  InProcessRun run(loaded, in_process_threads(config), fields);
  const double startup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  DrivenRun driven = drive_run(run, episodes, &files, "travel run");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  driven.closing.summary["model_calls"] = loaded.backends().model_calls_json();  // run-wide, by stage
  nlohmann::json timing = run_timing(driven.closing, seconds, /*through_services=*/false);
  timing["startup_seconds"] = startup_seconds;  // world, backends
  timing["run_seconds"] = seconds - startup_seconds;
  return conclude(args, config, driven, files, episodes.size(), seconds, std::move(timing), "in-process");
}

}  // namespace

CommandAction add_run_command(CLI::App& command, const RunDefaults& defaults) {
  const auto args = std::make_shared<RunArguments>();
  args->data = defaults.data;
  args->out = defaults.out;
  args->report_by_default = defaults.report;
  command.add_option("--config", args->config, option_text::kConfig);
  command.add_option("--data", args->data, option_text::kData);
  command.add_option("--observations", args->observations, option_text::kObservations);
  command.add_option("--split", args->split, option_text::kSplit);
  command.add_option("--task", args->task, option_text::kTask)
      ->check(CLI::IsMember({"r2r", "reverie"}))
      ->capture_default_str();
  command.add_flag("--oracle-object-names", args->oracle_object_names,
                   "REVERIE: the embedded retrieval and grounding read the annotated objects' names, the benchmark's "
                   "answer key (an oracle, said in summary.json); by default a REVERIE run reads captions only");
  command.add_option("--scans", args->scans, option_text::kScans)->delimiter(',');
  command.add_option("--map", args->map, option_text::kMap);
  command.add_option("--threads", args->threads, "in-process worker threads (0 = one per core; default: the config's threads)");
  command.add_option("--seed", args->seed, "seed of the tie-break generator (default: the config's method.seed)");
  command.add_option("--out", args->out, option_text::kOut)->capture_default_str();
  command.add_option("--mode", args->mode, "in-process: one process | services: every stage a process (travel-launch)")
      ->check(CLI::IsMember({"in-process", "services"}))
      ->capture_default_str();
  command.add_option("--report", args->report,
                     args->report_by_default ? "write the HTML report (index.html) and plots/ here (default: <out>/report)"
                                            : "also write the HTML report (index.html) and plots/ here");
  command.add_flag("--estimate", args->estimate,
                   "print an upper bound of the model calls, tokens and price of this run, and ask nothing");
  add_plot_options(command, args->report_selection);
  return [args] { return run_command(*args); };
}

}  // namespace travel::cli
