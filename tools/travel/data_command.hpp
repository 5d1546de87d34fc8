#pragma once
// `travel data`: tools that build and check a data root. `import-reverie` regroups REVERIE's
// object annotations into observations/objects/<scan>.json (common/env/reverie_import.hpp);
// `check` says which parts a run would find (common/env/data_check.hpp); `make-r4r` joins a
// split's R2R paths into R4R's by the published rule (common/env/r4r_compose.hpp).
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

struct MakeR4rArguments {
  std::filesystem::path data;
  std::string split = "val_seen";
  std::filesystem::path out;
  double distance = 3.0;  // metres between A's end and B's start
};

void add_make_r4r_options(CLI::App& command, MakeR4rArguments& args);
// Writes the R4R file (an R2R-format array) and prints its counts to stdout.
int make_r4r_command(const MakeR4rArguments& args);

}  // namespace travel::cli
