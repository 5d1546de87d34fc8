// travel fit-ranking: fits the combined ranking's weights on a training split (ranking_fit.hpp),
// and a reranker of their best few (rerank.hpp), and writes the config with them. --task
// reverie fits on REVERIE's split: the right hypotheses are those from whose end the target is
// seen (the shorter the better), and perception reads captions only, as a REVERIE run's does.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "command_config.hpp"
#include "commands.hpp"
#include "common/core/error.hpp"
#include "common/core/option_text.hpp"
#include "common/core/progress.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/env/task.hpp"
#include "common/pipeline/loaded_pipeline.hpp"
#include "common/pipeline/ranking_examples.hpp"
#include "common/pipeline/run_episodes.hpp"

namespace travel::cli {

namespace {

struct FitRankingArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;
  std::string split = "train";
  std::string task = "r2r";  // reverie: fit on REVERIE's split, each hypothesis scored by its SPL
  std::vector<std::string> scans;
  std::vector<std::string> fixed;  // terms kept at the config's weight
  int rerank_top = 3;               // 0: no reranker
  std::filesystem::path out;
};

struct Choice {
  double ndtw = 0, accuracy = 0;
};

// The mean quality (nDTW, REVERIE: SPL) of the hypotheses `choose` chooses, and the share
// above `success` (R2R: success_ndtw; REVERIE: 0, the target seen).
Choice chosen(const std::vector<RankingExample>& examples, const std::function<size_t(const RankingExample&)>& choose,
              double success) {
  Choice c;
  for (const auto& e : examples) {
    const double ndtw = e.ndtw[static_cast<Eigen::Index>(choose(e))];
    c.ndtw += ndtw;
    c.accuracy += ndtw > success ? 1.0 : 0.0;
  }
  if (!examples.empty()) c.ndtw /= static_cast<double>(examples.size()), c.accuracy /= static_cast<double>(examples.size());
  return c;
}

std::function<size_t(const RankingExample&)> by(const RankingWeights& weights) {
  return [&weights](const RankingExample& e) { return best_hypothesis(e, weights); };
}

std::function<size_t(const RankingExample&)> by(const Reranker& rerank) {
  return [&rerank](const RankingExample& e) { return reranked_best(e, rerank); };
}

// A number of the reranker as the config writes it: five significant digits.
YAML::Node rounded(const std::vector<double>& numbers) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (double x : numbers) list.push_back(fmt::format("{:.5g}", x));
  list.SetStyle(YAML::EmitterStyle::Flow);
  return list;
}

void write_config(const Config& config, Task task, const RankingWeights& w, const Reranker& rerank, size_t examples,
                  const std::filesystem::path& file) {
  YAML::Node root = YAML::LoadFile(config.source.string());
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  YAML::Node weights = root["method"]["weights"];
  for (size_t t = 0; t < kRankingTermCount; ++t) weights[std::string(kRankingTermNames[t])] = w.terms[t];
  weights["goal_room"] = w.goal_room;
  if (w.goal_object != 0) weights["goal_object"] = w.goal_object;
  root["method"].remove("rerank");
  YAML::Node r = root["method"]["rerank"];
  r["top"] = rerank.top;  // 0: none, rather than the built-in one
  if (rerank.active()) {
    r["mean"] = rounded(rerank.mean);
    r["scale"] = rounded(rerank.scale);
    r["linear"] = rounded(rerank.linear);
    r["bias"] = rounded(rerank.bias);
    r["output"] = rounded(rerank.output);
    for (const auto& row : rerank.hidden) r["hidden"].push_back(rounded(row));
  }
  std::ofstream out(file);
  if (!out) throw Error("cannot write " + file.string());
  out << "# " << config.source.filename().string() << " with method.weights fitted by travel fit-ranking on "
      << config.split << (task == Task::kReverie ? " of REVERIE" : "") << " (" << examples << " episodes)\n"
      << YAML::Dump(root) << "\n";
}

RankingFitOptions fit_options(const std::vector<std::string>& fixed) {
  RankingFitOptions options;
  for (const auto& name : fixed) {
    const auto* at = std::find(kRankingTermNames.begin(), kRankingTermNames.end(), name);
    if (at == kRankingTermNames.end()) throw Error("--fixed: '" + name + "' is not a term of the combined ranking");
    options.fixed.push_back(static_cast<RankingTerm>(at - kRankingTermNames.begin()));
  }
  return options;
}

int fit_ranking_command(const FitRankingArguments& args) {
  const RankingFitOptions options = fit_options(args.fixed);
  RerankFitOptions rerank;
  rerank.top = args.rerank_top;
  Config config = command_config(args.config, {args.data, args.observations, std::nullopt});
  config.split = args.split;
  if (!args.scans.empty()) config.scans = args.scans;
  if (config.method.ranking != Ranking::kCombined)
    throw Error(config.source.string() + ": 'method.ranking' must be combined to fit its weights");
  const Task task = parse_task(args.task);
  if (task == Task::kReverie) set_reverie_perception(config, false);  // captions only, as a REVERIE run
  const DataRoot root = run_data_root(config);
  const std::filesystem::path split_file = root.split(config.split, task);
  const std::set<std::string> scans(config.scans.begin(), config.scans.end());
  const auto episodes = load_r2r_episodes(split_file, scans, task);
  if (episodes.empty()) throw Error("no episodes in " + split_file.string() + " for the selected scans");

  if (config.method.hypotheses != HypothesisMode::kAllNodes) rerank.top = 0;  // it reranks all_nodes only
  rerank.top = std::min(rerank.top, config.method.keep_hypotheses);         // as the method does
  config.method.keep_hypotheses = 1 << 20;  // every hypothesis, with its whole grounding
  config.method.lazy_grounding = false;
  config.method.repeats = 1;
  const LoadedPipeline loaded(config);
  const World& world = loaded.world();
  const MethodOptions& method = loaded.method();
  const InProcessPipeline& pipeline = loaded.pipeline();
  Progress progress("travel fit-ranking", episodes.size());
  const auto results = run_episodes(pipeline, episodes, config.threads, [&](size_t done, size_t) { progress.update(done); });
  progress.finish();
  const std::vector<RankingExample> examples = ranking_examples(results, world, method);
  if (examples.empty()) throw Error("no episode of " + split_file.string() + " has hypotheses to learn from");
  const double success = task == Task::kReverie ? 0.0 : method.success_ndtw;
  const char* quality = task == Task::kReverie ? "SPL" : "nDTW";
  const char* share = task == Task::kReverie ? "success" : "accuracy";

  // Held out by scan first (sorted scans, alternating), to show the fit generalises; then on all.
  std::set<std::string> example_scans;
  for (const auto& e : examples) example_scans.insert(e.scan);
  std::set<std::string> even_scans;
  bool even = true;
  for (const auto& scan : example_scans) {
    if (even) even_scans.insert(scan);
    even = !even;
  }
  std::vector<RankingExample> half_a, half_b;
  for (const auto& e : examples) (even_scans.count(e.scan) ? half_a : half_b).push_back(e);
  const RankingWeights& start = config.method.weights;
  if (!half_a.empty() && !half_b.empty()) {
    const RankingWeights half = fit_ranking(half_a, start, options);
    const Choice before = chosen(half_b, by(start), success), after = chosen(half_b, by(half), success);
    spdlog::info("fitted on half the scans, on the other half ({} episodes): chosen {} {:.2f} -> {:.2f}, "
                 "{} {:.2f} -> {:.2f}",
                 half_b.size(), quality, 100 * before.ndtw, 100 * after.ndtw, share, 100 * before.accuracy,
                 100 * after.accuracy);
    if (rerank.top > 0) {
      const auto narrowed_b = best_of(half_b, half, rerank.top);
      const Reranker half_rerank = fit_reranker(best_of(half_a, half, rerank.top), rerank);
      const Choice reranked = chosen(narrowed_b, by(half_rerank), success);
      spdlog::info("reranking its {} best, on the other half: chosen {} {:.2f} -> {:.2f}, {} {:.2f} -> {:.2f}",
                   rerank.top, quality, 100 * after.ndtw, 100 * reranked.ndtw, share, 100 * after.accuracy,
                   100 * reranked.accuracy);
    }
  }
  const RankingWeights fitted = fit_ranking(examples, start, options);
  const Choice before = chosen(examples, by(start), success), after = chosen(examples, by(fitted), success);
  spdlog::info("all {} episodes: chosen {} {:.2f} -> {:.2f}, {} {:.2f} -> {:.2f}", examples.size(), quality,
               100 * before.ndtw, 100 * after.ndtw, share, 100 * before.accuracy, 100 * after.accuracy);
  for (size_t t = 0; t < kRankingTermCount; ++t)
    spdlog::info("  {:<13} {:+.4f} -> {:+.4f}", kRankingTermNames[t], start.terms[t], fitted.terms[t]);
  Reranker fitted_rerank;
  if (rerank.top > 0) {
    const auto narrowed = best_of(examples, fitted, rerank.top);
    fitted_rerank = fit_reranker(narrowed, rerank);
    const Choice reranked = chosen(narrowed, by(fitted_rerank), success);
    spdlog::info("reranking its {} best, all {} episodes: chosen {} {:.2f} -> {:.2f}, {} {:.2f} -> {:.2f}", rerank.top,
                 examples.size(), quality, 100 * after.ndtw, 100 * reranked.ndtw, share, 100 * after.accuracy,
                 100 * reranked.accuracy);
  }
  write_config(config, task, fitted, fitted_rerank, examples.size(), args.out);
  spdlog::info("-> {}", args.out.string());
  return 0;
}

}  // namespace

CommandAction add_fit_ranking_command(CLI::App& command) {
  const auto args = std::make_shared<FitRankingArguments>();
  command.add_option("--config", args->config, option_text::kConfig);
  command.add_option("--data", args->data, option_text::kData);
  command.add_option("--observations", args->observations, option_text::kObservations);
  command.add_option("--split", args->split, "the training split to fit on (never an evaluation split)")
      ->capture_default_str();
  command.add_option("--task", args->task,
                     "r2r | reverie: REVERIE's split (reverie/REVERIE_<split>.json), each hypothesis scored by "
                     "REVERIE's SPL, captions only")
      ->check(CLI::IsMember({"r2r", "reverie"}))
      ->capture_default_str();
  command.add_option("--scans", args->scans, option_text::kScans)->delimiter(',');
  command.add_option("--fixed", args->fixed, "terms whose weights stay as the config has them (e.g. turns,climbs)")
      ->delimiter(',');
  command.add_option("--rerank-top", args->rerank_top,
                     "also fit a reranker of the fitted ranking's N best hypotheses (method.rerank); 0: none")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  command.add_option("--out", args->out, "write the config with the fitted weights here")->required();
  return [args] { return fit_ranking_command(*args); };
}

}  // namespace travel::cli
