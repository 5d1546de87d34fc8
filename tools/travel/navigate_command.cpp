#include "navigate_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <fstream>
#include <iostream>

#include "command_config.hpp"
#include "common/config/config.hpp"
#include "common/core/error.hpp"
#include "common/core/option_text.hpp"
#include "common/eval/result_json.hpp"
#include "common/pipeline/in_process_pipeline.hpp"
#include "common/report/bev_plot.hpp"
#include "common/report/episode_record.hpp"
#include "common/report/floor_levels.hpp"
#include "common/stages/backend_factory.hpp"
#include "submit_command.hpp"

namespace travel::cli {

namespace {

// The record the pipeline gives in-process.
nlohmann::json navigate_in_process(const Config& config, const DataRoot& root, const Episode& episode) {
  const World world(root, parse_map_kind(config.map));
  const BackendSet backends = make_backends(config);
  MethodOptions method = config.method;
  prepare_method(method, root);
  const InProcessPipeline pipeline(world, backends.view(), method);
  return result_to_json(pipeline.run(episode));
}

// The record the services give: a one-episode run whose evaluator writes into a directory here.
nlohmann::json navigate_through(const std::string& coordinator, const NavigateArguments& args, const Episode& episode) {
  std::string pattern = (std::filesystem::temp_directory_path() / "travel-navigate-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw Error("could not create a temporary directory in " + pattern);
  const std::filesystem::path dir = pattern;
  SubmitOptions options;
  options.run_id = "travel-navigate-" + std::to_string(::getpid());
  options.out_dir = dir;
  options.progress_label = "travel navigate";
  options.security = services::resolve_security({}, args.security, {.connects = true});
  const SubmitResult result = submit_episodes(coordinator, {episode}, options);
  std::error_code ignored;
  const auto file = dir / "episodes.jsonl";
  if (!result.report_written || !std::filesystem::exists(file)) {
    std::filesystem::remove_all(dir, ignored);
    throw Error("the services finished the episode but wrote no record into " + dir.string() +
                " (is their evaluator on another host? it writes the run where it runs)" +
                (result.report_error.empty() ? "" : ": " + result.report_error));
  }
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::filesystem::remove_all(dir, ignored);
  return nlohmann::json::parse(line);
}

void print_record(const nlohmann::json& record, const NavGraph& graph) {
  const auto levels = report::find_floor_levels(graph);
  const auto where = [&](const std::string& id) {
    const int i = graph.index_of(id);
    if (i < 0) return std::string("(not on the graph)");
    const auto& p = graph.position(i);
    return fmt::format("floor {}  x {:7.2f}  y {:7.2f}  z {:6.2f}", levels.floor_of[static_cast<size_t>(i)] + 1, p.x(),
                       p.y(), p.z());
  };
  std::cout << "landmarks:";
  for (const auto& l : record["landmarks"]) std::cout << " [" << l.get<std::string>() << "]";
  std::cout << "\ntop goals:\n";
  for (const auto& g : record["goals"])
    std::cout << fmt::format("  {:.4f}  {}  {}\n", g["score"].get<double>(), where(g["id"]), g["id"].get<std::string>());
  if (!record["note"].is_null()) std::cout << "note: " << record["note"].get<std::string>() << "\n";
  std::cout << "path (" << record["chosen"].size() << " viewpoints):\n";
  for (const auto& vp : record["chosen"]) std::cout << "  " << where(vp) << "  " << vp.get<std::string>() << "\n";
}

}  // namespace

void add_navigate_options(CLI::App& command, NavigateArguments& args) {
  command.add_option("--config", args.config, option_text::kConfig);
  command.add_option("--data", args.data, option_text::kData);
  command.add_option("--observations", args.observations, option_text::kObservations);
  command.add_option("--map", args.map, option_text::kMap);
  command.add_option("--scan", args.scan, "the scan (building) to navigate in")->required();
  command.add_option("--start", args.start, "the viewpoint to start from")->required();
  command.add_option("--heading", args.heading, "the start heading, radians (the simulator's frame)")->capture_default_str();
  command.add_option("--id", args.id, "the episode id in the record (with method.seed, it breaks ties between paths)")
      ->capture_default_str();
  command.add_option("--png", args.png, "also draw the bird's-eye view of the path here");
  command.add_flag("--json", args.json, "print one record in the episodes.jsonl form instead");
  command.add_option("--coordinator", args.coordinator, "ask running services at this endpoint instead of computing here");
  services::add_security_flags(command, args.security, {.connects = true});
  command.add_option("instruction", args.instruction, "the navigation instruction")->required();
}

int navigate_command(const NavigateArguments& args) {
  Config config = command_config(args.config, {args.data, args.observations, args.map});
  const DataRoot root = run_data_root(config);
  if (!std::filesystem::exists(root.connectivity(args.scan)))
    throw Error("--scan: no scan '" + args.scan + "' under " + root.root().string() + " (" +
                root.connectivity(args.scan).string() + " does not exist)");
  const World graphs(root, parse_map_kind(config.map), false);
  const auto scene = graphs.scene(args.scan);
  if (!scene->full_graph().contains(args.start))
    throw Error("--start: " + args.start + " is not a viewpoint of scan " + args.scan);
  if (args.instruction.find_first_not_of(" \t\n") == std::string::npos) throw Error("the instruction is empty");

  Episode episode;
  episode.id = args.id;
  episode.scan = args.scan;
  episode.instruction = args.instruction;
  episode.heading = args.heading;
  episode.reference = {args.start};
  episode.has_reference = false;
  const nlohmann::json record =
      args.coordinator ? navigate_through(*args.coordinator, args, episode) : navigate_in_process(config, root, episode);
  if (record["error"].is_string()) {
    std::cerr << "travel navigate: " << record["error"].get<std::string>() << "\n";
    if (args.json) std::cout << record.dump() << "\n";
    return 1;
  }
  if (args.json)
    std::cout << record.dump() << "\n";
  else
    print_record(record, scene->full_graph());
  if (args.png) {
    const auto levels = report::find_floor_levels(scene->full_graph());
    report::plot_episode(report::parse_episode_record(record), scene->full_graph(), levels).write_png(args.png->string());
    spdlog::info("wrote {}", args.png->string());
  }
  return 0;
}

}  // namespace travel::cli
