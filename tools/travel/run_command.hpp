#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "report_command.hpp"

namespace travel::cli {

// What `travel run` and `travel demo` take on the command line; each set field overrides the config.
struct RunArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;  // an observations overlay over the data root
  std::optional<std::string> split;
  std::string task = "r2r";  // r2r | reverie: the split's file and its scoring
  bool oracle_object_names = false;  // REVERIE: let the embedded backends read the objects' names
  std::vector<std::string> scans;
  std::optional<std::string> map;
  std::optional<int> threads;
  std::optional<uint64_t> seed;
  std::filesystem::path out = "out/run";
  std::string mode = "in-process";
  bool estimate = false;  // print the upper bound of model calls and cost, run nothing
  std::optional<std::filesystem::path> report;  // write the HTML report and plots here
  bool report_by_default = false;                // travel demo: into <out>/report unless --report says
  ReportSelection report_selection;
};

void add_run_options(CLI::App& command, RunArguments& args);
int run_command(const RunArguments& args);

}  // namespace travel::cli
