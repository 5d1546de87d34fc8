// `travel retrieve`: the top-k nodes of a scan's planning map for one landmark, with their
// scores, printed and optionally drawn on the bird's-eye view (the paper's Figure 3 in spirit);
// with --relevant-near, their precision; with --episodes, the mean Precision@k of the last
// landmarks of a run (the paper's Table 1; common/eval/retrieval_precision.hpp).
#include <spdlog/spdlog.h>

#include <iostream>
#include <string>

#include "command_config.hpp"
#include "commands.hpp"
#include "common/backends/backend_factory.hpp"
#include "common/config/config.hpp"
#include "common/core/error.hpp"
#include "common/core/option_text.hpp"
#include "common/env/world.hpp"
#include "common/eval/retrieval_precision.hpp"
#include "common/report/floor_levels.hpp"
#include "common/report/retrieval_plot.hpp"

namespace travel::cli {

namespace {

struct RetrieveArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;
  std::optional<std::string> map;
  std::string scan;
  std::string landmark;
  int top_k = 5;
  std::optional<std::filesystem::path> png;
  std::optional<std::string> relevant_near;     // a goal viewpoint: print precision at top-k
  std::optional<std::filesystem::path> episodes;  // a run's episodes.jsonl: the paper's Table 1
};

int retrieve_command(const RetrieveArguments& args) {
  Config config = command_config(args.config, {args.data, args.observations, args.map});
  const DataRoot root = run_data_root(config);
  StageSelection which;
  which.landmarks = which.grounding = which.rating = false;
  if (args.episodes) {
    const World world(root, parse_map_kind(config.map), {.cache_dir = config.cache_dir});
    const BackendSet backends = make_backends(config, which);
    auto queries = retrieval_queries(*args.episodes);
    if (!args.scan.empty()) std::erase_if(queries, [&](const auto& q) { return q.first.first != args.scan; });
    const RetrievalPrecision p = mean_precision_at_k(world, *backends.retriever, queries, args.top_k);
    std::cout << fmt::format("precision@{} over {} (scan, last landmark) pairs of {} ({} retriever, {} map): "
                             "{:.1f} % near the goal, {:.1f} % by object name\n",
                             args.top_k, p.pairs, args.episodes->string(), config.retrieval.kind, config.map,
                             100 * p.near_goal, 100 * p.by_name);
    return 0;
  }
  if (args.scan.empty() || args.landmark.empty()) throw Error("travel retrieve needs --scan and --landmark (or --episodes)");
  if (!std::filesystem::exists(root.connectivity(args.scan)))
    throw Error("no scan '" + args.scan + "' under " + root.root().string() + ": " +
                root.connectivity(args.scan).string() + " does not exist");
  const World world(root, parse_map_kind(config.map), {.cache_dir = config.cache_dir});
  const auto scene = world.scene(args.scan);
  const BackendSet backends = make_backends(config, which);
  const auto ranked = backends.retriever->retrieve(*scene, {args.landmark}, args.top_k);

  const NavGraph& graph = scene->full_graph();
  const auto levels = report::find_floor_levels(graph);
  std::cout << "top " << ranked.size() << " of " << scene->planning_map().size() << " nodes of " << args.scan << " ("
            << config.map << " map, " << config.retrieval.kind << " retriever) for \"" << args.landmark << "\":\n";
  std::cout << "rank  score    floor  x (m)    y (m)    viewpoint\n";
  for (size_t r = 0; r < ranked.size(); ++r) {
    const int i = graph.index_of(ranked[r].id);
    const auto p = i >= 0 ? graph.position(i) : Eigen::Vector3d::Zero().eval();
    std::cout << fmt::format("{:<5} {:<8.4f} {:<6} {:<8.2f} {:<8.2f} {}\n", r + 1, ranked[r].score,
                             i >= 0 ? levels.floor_of[i] + 1 : 0, p.x(), p.y(), ranked[r].id);
  }
  if (args.relevant_near) {
    if (!graph.contains(*args.relevant_near))
      throw Error("--relevant-near " + *args.relevant_near + " is not a viewpoint of scan " + args.scan);
    const auto [near, named] =
        precision_at_k(*scene, *backends.retriever, {args.scan, args.landmark, {*args.relevant_near}}, args.top_k);
    std::cout << fmt::format("precision@{}: {:.1f} % within 3 m of {}, {:.1f} % where an object named by its last word is annotated\n",
                             args.top_k, 100 * near, *args.relevant_near, 100 * named);
  }
  if (args.png) {
    report::plot_retrieval(args.landmark, ranked, graph, levels, config.retrieval.kind).write_png(args.png->string());
    spdlog::info("wrote {}", args.png->string());
  }
  return 0;
}

}  // namespace

CommandAction add_retrieve_command(CLI::App& command) {
  const auto args = std::make_shared<RetrieveArguments>();
  command.add_option("--config", args->config, option_text::kConfig);
  command.add_option("--data", args->data, option_text::kData);
  command.add_option("--observations", args->observations, option_text::kObservations);
  command.add_option("--map", args->map, option_text::kMap);
  command.add_option("--scan", args->scan, "the scan whose map is searched, e.g. 8WUmhLawc2A (required without --episodes)");
  command.add_option("--landmark", args->landmark,
                     "a landmark phrase, e.g. \"kitchen\" or \"the kitchen bar\" (required without --episodes)");
  command.add_option("--top-k", args->top_k, "nodes to list")->check(CLI::PositiveNumber)->capture_default_str();
  command.add_option("--png", args->png, "also draw them on the bird's-eye view into this PNG");
  command.add_option("--relevant-near", args->relevant_near,
                     "a goal viewpoint: also print the share of the top k within 3 m of it, and of those where an "
                     "object named by the landmark's last word is annotated");
  command.add_option("--episodes", args->episodes,
                     "a run's episodes.jsonl: mean precision at --top-k of each (scan, last landmark) pair, the "
                     "paper's Table 1 (relevant: within 3 m of the pair's goals; by object name)");
  return [args] { return retrieve_command(*args); };
}

}  // namespace travel::cli
