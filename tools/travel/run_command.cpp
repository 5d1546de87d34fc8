#include "run_command.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <set>

#include "command_config.hpp"
#include "common/pipeline/prepare_method.hpp"
#include "common/config/config.hpp"
#include "common/pipeline/run_options.hpp"
#include "common/core/error.hpp"
#include "common/core/progress.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/env/task.hpp"
#include "common/eval/observations_missing.hpp"
#include "common/eval/predictions.hpp"
#include "common/eval/report_writer.hpp"
#include "common/eval/summary.hpp"
#include "common/eval/timing.hpp"
#include "common/core/json_file.hpp"
#include "common/core/option_text.hpp"
#include "common/pipeline/run_episodes.hpp"
#include "common/backends/backend_factory.hpp"
#include "common/backends/call_estimate.hpp"
#include "common/net/security_flags.hpp"
#include "common/process/process.hpp"
#include "common/services/curve_config.hpp"
#include "submit_command.hpp"

namespace travel::cli {

void add_run_options(CLI::App& command, RunArguments& args) {
  command.add_option("--config", args.config, option_text::kConfig);
  command.add_option("--data", args.data, option_text::kData);
  command.add_option("--observations", args.observations, option_text::kObservations);
  command.add_option("--split", args.split, option_text::kSplit);
  command.add_option("--task", args.task, option_text::kTask)
      ->check(CLI::IsMember({"r2r", "reverie"}))
      ->capture_default_str();
  command.add_flag("--oracle-object-names", args.oracle_object_names,
                   "REVERIE: the embedded retrieval and grounding read the annotated objects' names, the benchmark's "
                   "answer key (an oracle, said in summary.json); by default a REVERIE run reads captions only");
  command.add_option("--scans", args.scans, option_text::kScans)->delimiter(',');
  command.add_option("--map", args.map, option_text::kMap);
  command.add_option("--threads", args.threads, "in-process worker threads (0 = one per core; default: the config's threads)");
  command.add_option("--seed", args.seed, "seed of the tie-break generator (default: the config's method.seed)");
  command.add_option("--out", args.out, option_text::kOut)->capture_default_str();
  command.add_option("--mode", args.mode, "in-process: one process | services: every stage a process (travel-launch)")
      ->check(CLI::IsMember({"in-process", "services"}))
      ->capture_default_str();
  command.add_option("--report", args.report,
                     args.report_by_default ? "write the HTML report (index.html) and plots/ here (default: <out>/report)"
                                            : "also write the HTML report (index.html) and plots/ here");
  command.add_flag("--estimate", args.estimate,
                   "print an upper bound of the model calls, tokens and price of this run, and ask nothing");
  add_plot_options(command, args.report_selection);
}

namespace {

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
  // REVERIE's target is named by the annotators' object labels: a run that read them would know
  // where the target is. Its embedded perception is the captions alone unless asked to be an oracle.
  if (args.task == "reverie" && config.retrieval.kind == "embedded") {
    if (!config.retrieval.options || !config.retrieval.options.IsMap())
      config.retrieval.options = YAML::Node(YAML::NodeType::Map);
    config.retrieval.options["use_objects"] = args.oracle_object_names;
  }
  if (args.oracle_object_names && args.task != "reverie")
    throw Error("--oracle-object-names is REVERIE's (--task reverie): R2R runs read the objects as their config says");
  return config;
}

// The summary.json fields of a REVERIE run: whether its perception read the objects' names.
void add_task_fields(const RunArguments& args, nlohmann::json& summary) {
  if (args.task == "reverie") summary["oracle_object_names"] = args.oracle_object_names;
}

// --mode services: the same episodes through the real service pipeline. travel-launch (from
// beside this executable) starts every process on private ipc:// endpoints in a temporary
// directory, with a copy of the config that carries this command line's overrides; the run is
// submitted as `travel submit` would, and the launcher is stopped with SIGTERM afterwards.
class ServicesRun {
 public:
  explicit ServicesRun(const RunArguments& args, const Config& config) : out_(std::filesystem::absolute(args.out)) {
    std::string pattern = (std::filesystem::temp_directory_path() / "travel-run-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw Error("could not create a temporary directory in " + pattern);
    dir_ = pattern;
    try {
      start(config);
    } catch (...) {
      stop();
      throw;
    }
  }
  ~ServicesRun() { stop(); }
  ServicesRun(const ServicesRun&) = delete;
  ServicesRun& operator=(const ServicesRun&) = delete;

  const std::string& coordinator() const { return coordinator_; }
  const std::filesystem::path& out() const { return out_; }

 private:
  void start(const Config& config) {
    const auto config_file = dir_ / "config.yaml";
    write_config(config, config_file);
    std::error_code error;
    const auto bin_dir = std::filesystem::read_symlink("/proc/self/exe", error).parent_path();
    const auto logs = out_ / "logs";
    launcher_ = deploy::Process::spawn({.executable = (bin_dir / "travel-launch").string(),
                                        .args = {"--config", config_file.string(), "--ipc-dir", dir_.string(),
                                                 "--log-dir", logs.string(), "--bin-dir", bin_dir.string()},
                                        .log_file = logs / "launcher.log"});
    const std::string prefix = "ready coordinator=";
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
    while (coordinator_.empty()) {
      auto line = launcher_.read_line(std::chrono::milliseconds(500));
      if (line && line->rfind(prefix, 0) == 0) coordinator_ = line->substr(prefix.size());
      if (!line && (!launcher_.running() || launcher_.stdout_fd() < 0 || launcher_.try_reap() ||
                    std::chrono::steady_clock::now() > deadline))
        throw Error("travel-launch did not get the services ready; see " + (logs / "launcher.log").string() +
                    " and the process logs beside it");
    }
    spdlog::info("services ready (coordinator {}, logs in {})", coordinator_, logs.string());
  }

  void stop() noexcept {
    if (launcher_.running()) {
      const auto status = launcher_.terminate(std::chrono::seconds(30));
      if (!status.success()) spdlog::warn("travel-launch {}", status.describe());
    }
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  // The user's config with this run's data root, cache, split, scans, map and seed written in.
  static void write_config(const Config& config, const std::filesystem::path& file) {
    YAML::Node root = YAML::LoadFile(config.source.string());
    if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    root["data_root"] = std::filesystem::absolute(config.data_root).string();
    if (!config.observations.empty()) root["observations"] = std::filesystem::absolute(config.observations).string();
    root["cache_dir"] = std::filesystem::absolute(config.cache_dir).string();
    root["split"] = config.split;
    root["map"] = config.map;
    if (!config.scans.empty()) root["scans"] = config.scans;
    root["method"]["seed"] = config.method.seed;
    const YAML::Node& retrieval = config.retrieval.options;
    if (retrieval && retrieval.IsMap() && retrieval["use_objects"])
      root["backends"]["retrieval"]["use_objects"] = retrieval["use_objects"].as<bool>();
    std::ofstream(file) << YAML::Dump(root) << "\n";
  }

  std::filesystem::path out_, dir_;
  deploy::Process launcher_;
  std::string coordinator_;
};

void print_timing(const std::string& mode, const nlohmann::json& t) {
  std::string line = fmt::format("timing ({}): wall {:.2f} s, {:.1f} episodes/s, latency p50 {:.1f} ms, p99 {:.1f} ms",
                                 mode, t["wall_seconds"].get<double>(), t["episodes_per_second"].get<double>(),
                                 t["latency_ms_p50"].get<double>(), t["latency_ms_p99"].get<double>());
  if (t.contains("requests_per_episode"))
    line += fmt::format(", {:.2f} requests per episode ({:.2f} to the stages)",
                        t["requests_per_episode"]["total"].get<double>(), t["requests_per_episode"]["stage"].get<double>());
  spdlog::info("{}", line);
}

int run_services(const RunArguments& args, const Config& config, const std::vector<Episode>& episodes) {
  const auto start = std::chrono::steady_clock::now();
  SubmitResult result;
  double startup_seconds = 0;
  {
    ServicesRun services(args, config);
    startup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    SubmitOptions options;
    options.run_id = "travel-run-" + std::to_string(::getpid());
    options.out_dir = services.out();
    options.progress_label = "travel run";
    options.split = config.split;
    options.security = net::resolve_security(curve_files(config.services.security), {}, {.connects = true});
    options.silence_timeout = std::chrono::milliseconds(
        std::max(60000, 2 * config.services.request_timeout_ms * std::max(1, config.services.request_retries)));
    result = submit_episodes(services.coordinator(), episodes, options);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info("services run of {} episodes took {:.2f} s (start-up and shut-down included)", episodes.size(), seconds);
  // The evaluator wrote the report; the timing only the client and this command see is added.
  const auto summary_file = std::filesystem::path(args.out) / "summary.json";
  if (result.report_written && std::filesystem::exists(summary_file)) {
    nlohmann::json timing = submission_timing(result, seconds);
    timing["startup_seconds"] = startup_seconds;
    try {
      nlohmann::json summary = read_json_file(summary_file);
      summary["wall_seconds"] = seconds;
      summary["timing"] = timing;
      add_task_fields(args, summary);
      std::ofstream(summary_file, std::ios::trunc) << summary.dump(2) << '\n';
    } catch (const std::exception& e) {
      spdlog::warn("could not add the timing to {}: {}", summary_file.string(), e.what());
    }
    print_timing("services", timing);
    if (const auto dir = report_dir(args)) write_report_for_run(args.out, *dir, config.data_root, args.report_selection);
  }
  return report_submission(result, episodes.size());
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

}  // namespace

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
  World world(root, parse_map_kind(config.map), {.cache_dir = config.cache_dir});
  const BackendSet backends = make_backends(config);
  MethodOptions method = config.method;
  prepare_method(method, root, config.cache_dir);
  const InProcessPipeline pipeline(world, backends.view(), method);
  std::set<std::string> episode_scans;
  for (const auto& episode : episodes) episode_scans.insert(episode.scan);
  const ObservationsMissing observations_missing = find_observations_missing(world, episode_scans);
  Progress progress("travel run", episodes.size());
  std::vector<double> latency_seconds;
  const auto processing_start = std::chrono::steady_clock::now();
  const auto results = run_episodes(
      pipeline, episodes, in_process_threads(config), [&](size_t done, size_t total) { progress.update(done); (void)total; },
      &latency_seconds);
  const double processing_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - processing_start).count();
  progress.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  Summary summary = summarize(results, config.method.repeats, config.method.success_ndtw);
  summary.observations_missing = observations_missing;
  summary.retrieval_precision = precision_of_results(world, results);
  nlohmann::json extra = run_summary_fields(config);
  extra.update(nlohmann::json{{"mode", args.mode}, {"split", config.split}, {"wall_seconds", seconds}});
  add_task_fields(args, extra);
  extra["model_calls"] = backends.model_calls_json();  // run-wide, by stage; {} with embedded backends only
  extra["timing"] = timing_json(seconds, results.size(), latency_seconds);
  extra["timing"]["startup_seconds"] = seconds - processing_seconds;  // world, backends
  extra["timing"]["run_seconds"] = processing_seconds;
  write_report(args.out, results, summary, extra);
  write_predictions(args.out, world);
  if (summary.errors > 0) spdlog::warn("{}", failures_line(summary));
  spdlog::info("{} episodes ({} errors) in {:.2f} s: nDTW {:.1f}, accuracy {:.1f}, SR {:.1f}, SPL {:.1f} -> {}",
               summary.episodes, summary.errors, seconds, 100 * summary.overall.ndtw, 100 * summary.overall.accuracy,
               100 * summary.overall.sr, 100 * summary.overall.spl, args.out.string());
  print_timing("in-process", extra["timing"]);
  if (const auto dir = report_dir(args)) write_report_for_run(args.out, *dir, config.data_root, args.report_selection);
  for (const auto& r : results)
    if (!r.ok()) spdlog::warn("episode {}: {}", r.episode.id, r.error);
  return summary.errors == 0 ? 0 : 1;
}

}  // namespace travel::cli
