#include "data_command.hpp"

#include <spdlog/spdlog.h>

#include <fstream>
#include <cstdio>

#include "common/core/error.hpp"
#include "common/core/option_text.hpp"
#include "common/env/data_check.hpp"
#include "common/env/task.hpp"
#include "common/env/reverie_import.hpp"

namespace travel::cli {

void add_import_reverie_options(CLI::App& command, ImportReverieArguments& args) {
  command.add_option("--bbox-dir", args.bbox_dir, "REVERIE's BBox folder (<scan>_<viewpoint>.json files)")->required();
  command.add_option("--out", args.out, "where <scan>.json go, e.g. DATA/observations/objects")->required();
}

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

void add_data_check_options(CLI::App& command, DataCheckArguments& args) {
  command.add_option("--data", args.data, "the data root to check")->required();
  command.add_option("--observations", args.observations, option_text::kObservations);
  command.add_option("--split", args.split, "the R2R split a run would read (r2r/R2R_<split>.json)")
      ->capture_default_str();
  command.add_option("--task", args.task, "r2r | reverie: REVERIE's split is reverie/REVERIE_<split>.json")
      ->check(CLI::IsMember({"r2r", "reverie"}))
      ->capture_default_str();
}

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

}  // namespace travel::cli
