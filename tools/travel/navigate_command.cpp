// `travel navigate`: a path for a new instruction in a mapped building, no reference needed.
// Prints the landmarks, the top goals and the chosen path (viewpoint ids with positions and
// floors), or with --json one record in the episodes.jsonl form; --png draws the bird's-eye
// view. In-process by default; --coordinator asks running services (their evaluator must write
// where this host reads: it writes the one-episode run into a temporary directory here).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <string>

#include "command_config.hpp"
#include "commands.hpp"
#include "common/config/config.hpp"
#include "common/core/error.hpp"
#include "common/core/option_text.hpp"
#include "common/net/security_flags.hpp"
#include "common/report/bev_plot.hpp"
#include "common/report/episode_record.hpp"
#include "common/report/floor_levels.hpp"
#include "common/run/navigator.hpp"

namespace travel::cli {

namespace {

struct NavigateArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;
  std::optional<std::string> map;
  std::string scan;
  std::string start;
  double heading = 0.0;
  std::string id = "navigate";  // the record's id; with the seed, what breaks ties between paths
  std::string instruction;
  std::optional<std::filesystem::path> png;
  bool json = false;
  std::optional<std::string> coordinator;
  net::SecurityFlags security;
};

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

// 0 with a path; 1 when the episode failed (its error printed); 2 on bad input.
int navigate_command(const NavigateArguments& args) {
  const Config config = command_config(args.config, {args.data, args.observations, args.map});
  const auto navigator =
      args.coordinator ? std::make_unique<Navigator>(config, *args.coordinator,
                                                     net::resolve_security({}, args.security, {.connects = true}))
                       : std::make_unique<Navigator>(config, 1);
  Episode episode;
  try {
    episode = navigator->episode({args.scan, args.start, args.instruction, args.id, args.heading});
  } catch (const BadNavigation& e) {
    throw Error((e.field() == "instruction" ? std::string("") : "--" + e.field() + ": ") + e.what());
  }
  const nlohmann::json record = navigator->navigate(episode);
  if (record["error"].is_string()) {
    std::cerr << "travel navigate: " << record["error"].get<std::string>() << "\n";
    if (args.json) std::cout << record.dump() << "\n";
    return 1;
  }
  const NavGraph& graph = navigator->graphs().scene(args.scan)->full_graph();
  if (args.json)
    std::cout << record.dump() << "\n";
  else
    print_record(record, graph);
  if (args.png) {
    report::plot_episode(report::parse_episode_record(record), graph, report::find_floor_levels(graph))
        .write_png(args.png->string());
    spdlog::info("wrote {}", args.png->string());
  }
  return 0;
}

}  // namespace

CommandAction add_navigate_command(CLI::App& command) {
  const auto args = std::make_shared<NavigateArguments>();
  command.add_option("--config", args->config, option_text::kConfig);
  command.add_option("--data", args->data, option_text::kData);
  command.add_option("--observations", args->observations, option_text::kObservations);
  command.add_option("--map", args->map, option_text::kMap);
  command.add_option("--scan", args->scan, "the scan (building) to navigate in")->required();
  command.add_option("--start", args->start, "the viewpoint to start from")->required();
  command.add_option("--heading", args->heading, "the start heading, radians (the simulator's frame)")->capture_default_str();
  command.add_option("--id", args->id, "the episode id in the record (with method.seed, it breaks ties between paths)")
      ->capture_default_str();
  command.add_option("--png", args->png, "also draw the bird's-eye view of the path here");
  command.add_flag("--json", args->json, "print one record in the episodes.jsonl form instead");
  command.add_option("--coordinator", args->coordinator, "ask running services at this endpoint instead of computing here");
  net::add_security_flags(command, args->security, {.connects = true});
  command.add_option("instruction", args->instruction, "the navigation instruction")->required();
  return [args] { return navigate_command(*args); };
}

}  // namespace travel::cli
