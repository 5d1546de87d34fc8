#pragma once
// `travel data`: tools that build a data root. `import-reverie` regroups REVERIE's object
// annotations into observations/objects/<scan>.json (common/data/reverie_import.hpp).
#include <filesystem>

#include <CLI/CLI.hpp>

namespace travel::cli {

struct ImportReverieArguments {
  std::filesystem::path bbox_dir;
  std::filesystem::path out;
};

void add_import_reverie_options(CLI::App& command, ImportReverieArguments& args);
int import_reverie_command(const ImportReverieArguments& args);

}  // namespace travel::cli
