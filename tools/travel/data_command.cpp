// `travel data`: tools that build and check a data root. `import-reverie` regroups REVERIE's
// object annotations into observations/objects/<scan>.json (common/env/reverie_import.hpp);
// `check` says which parts a run would find (common/env/data_check.hpp); `make-r4r` joins a
// split's R2R paths into R4R's by the published rule (common/env/r4r_compose.hpp).
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "commands.hpp"
#include "common/core/error.hpp"
#include "common/core/json_file.hpp"
#include "common/core/option_text.hpp"
#include "common/env/data_check.hpp"
#include "common/env/data_root.hpp"
#include "common/env/nav_graph.hpp"
#include "common/env/r4r_compose.hpp"
#include "common/env/reverie_import.hpp"
#include "common/env/task.hpp"

namespace travel::cli {

namespace {

struct ImportReverieArguments {
  std::filesystem::path bbox_dir;
  std::filesystem::path out;
};

int import_reverie_command(const ImportReverieArguments& args) {
  const auto per_scan = import_reverie_bboxes(args.bbox_dir);
  if (per_scan.empty()) throw Error("no <scan>_<viewpoint>.json files in " + args.bbox_dir.string());
  std::filesystem::create_directories(args.out);
  for (const auto& [scan, objects] : per_scan) {
    const auto file = args.out / (scan + ".json");
    std::ofstream out(file, std::ios::trunc);
    out << objects.dump() << '\n';
    if (!out) throw Error("could not write " + file.string());
    spdlog::info("{}: {} viewpoints -> {}", scan, objects.size(), file.string());
  }
  return 0;
}

struct DataCheckArguments {
  std::filesystem::path data;
  std::filesystem::path observations;  // an overlay (travel caption --out); empty: none
  std::string split = "val_seen";
  std::string task = "r2r";  // r2r | reverie
};

// One line per part to stdout; 0 when every part is found, 1 otherwise.
int data_check_command(const DataCheckArguments& args) {
  if (!std::filesystem::is_directory(args.data))
    throw Error("data root " + args.data.string() + " is not a directory");
  bool complete = true;
  for (const DataPart& part : check_data_root(DataRoot(args.data, args.observations), args.split, parse_task(args.task))) {
    std::printf("%-9s %-13s %s\n", to_string(part.state), part.name.c_str(), part.detail.c_str());
    if (!part.source.empty()) std::printf("%-9s %-13s get it: %s\n", "", "", part.source.c_str());
    complete = complete && part.state == DataPart::State::kFound;
  }
  std::printf("%s\n", complete ? "a run on this split finds everything it reads"
                                : "a run on this split would lack the parts above that are not found");
  return complete ? 0 : 1;
}

struct MakeR4rArguments {
  std::filesystem::path data;
  std::string split = "val_seen";
  std::filesystem::path out;
  double distance = 3.0;  // metres between A's end and B's start
};

// Writes the R4R file (an R2R-format array) and prints its counts to stdout.
int make_r4r_command(const MakeR4rArguments& args) {
  const DataRoot root(args.data);
  const auto file = root.split(args.split);
  std::map<std::string, NavGraph> graphs;
  const auto graph_of = [&](const std::string& scan) -> const NavGraph& {
    auto it = graphs.find(scan);
    if (it == graphs.end()) it = graphs.emplace(scan, NavGraph::from_connectivity(root.connectivity(scan), scan)).first;
    return it->second;
  };
  const R4rSet set = compose_r4r(read_json_file(file), file.string(), graph_of, args.distance);
  if (args.out.has_parent_path()) std::filesystem::create_directories(args.out.parent_path());
  std::ofstream out(args.out, std::ios::trunc);
  out << "[\n";  // one path a line
  for (size_t i = 0; i < set.paths.size(); ++i) out << set.paths[i].dump() << (i + 1 < set.paths.size() ? ",\n" : "\n");
  out << "]\n";
  out.close();
  if (!out) throw Error("could not write " + args.out.string());
  double metres = 0.0, steps = 0.0;
  for (const auto& p : set.paths) metres += p["distance"].get<double>(), steps += static_cast<double>(p["path"].size());
  const double n = set.paths.empty() ? 1.0 : static_cast<double>(set.paths.size());
  std::printf("%zu paths, %zu instructions from %s (joints of at most %g m; %zu pairs farther)\n", set.paths.size(),
              set.instructions, file.string().c_str(), args.distance, set.filtered_by_distance);
  std::printf("mean path %.2f m, %.2f viewpoints -> %s\n", metres / n, steps / n, args.out.string().c_str());
  return 0;
}

}  // namespace

CommandAction add_import_reverie_command(CLI::App& command) {
  const auto args = std::make_shared<ImportReverieArguments>();
  command.add_option("--bbox-dir", args->bbox_dir, "REVERIE's BBox folder (<scan>_<viewpoint>.json files)")->required();
  command.add_option("--out", args->out, "where <scan>.json go, e.g. DATA/observations/objects")->required();
  return [args] { return import_reverie_command(*args); };
}

CommandAction add_data_check_command(CLI::App& command) {
  const auto args = std::make_shared<DataCheckArguments>();
  command.add_option("--data", args->data, "the data root to check")->required();
  command.add_option("--observations", args->observations, option_text::kObservations);
  command.add_option("--split", args->split, "the R2R split a run would read (r2r/R2R_<split>.json)")
      ->capture_default_str();
  command.add_option("--task", args->task, "r2r | reverie: REVERIE's split is reverie/REVERIE_<split>.json")
      ->check(CLI::IsMember({"r2r", "reverie"}))
      ->capture_default_str();
  return [args] { return data_check_command(*args); };
}

CommandAction add_make_r4r_command(CLI::App& command) {
  const auto args = std::make_shared<MakeR4rArguments>();
  command.add_option("--data", args->data, "data root with r2r/R2R_<split>.json and mp3d/connectivity/")->required();
  command.add_option("--split", args->split, "the R2R split to join (r2r/R2R_<split>.json)")->capture_default_str();
  command.add_option("--out", args->out, "the R4R file to write (R2R format; e.g. DATA2/r2r/R2R_r4r_val_seen.json)")
      ->required();
  command.add_option("--distance", args->distance, "join A and B where A's end is at most this many metres from B's start")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  return [args] { return make_r4r_command(*args); };
}

}  // namespace travel::cli
