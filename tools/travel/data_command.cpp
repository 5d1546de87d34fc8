#include "data_command.hpp"

#include <spdlog/spdlog.h>

#include <fstream>

#include "common/core/error.hpp"
#include "common/data/reverie_import.hpp"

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

}  // namespace travel::cli
