#pragma once
// `travel data`: tools that build and check a data root. `import-reverie` regroups REVERIE's
// object annotations into observations/objects/<scan>.json (common/env/reverie_import.hpp);
// `check` says which parts a run would find (common/env/data_check.hpp).
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

namespace travel::cli {

struct ImportReverieArguments {
  std::filesystem::path bbox_dir;
  std::filesystem::path out;
};

void add_import_reverie_options(CLI::App& command, ImportReverieArguments& args);
int import_reverie_command(const ImportReverieArguments& args);

struct DataCheckArguments {
  std::filesystem::path data;
  std::filesystem::path observations;  // an overlay (travel caption --out); empty: none
  std::string split = "val_seen";
  std::string task = "r2r";  // r2r | reverie
};

void add_data_check_options(CLI::App& command, DataCheckArguments& args);
// One line per part to stdout; 0 when every part is found, 1 otherwise.
int data_check_command(const DataCheckArguments& args);

}  // namespace travel::cli
