#pragma once
// `travel eval`: scores any agent's trajectories (the R2R results format, or this project's
// episodes.jsonl) on a split with the same metrics, summary.json, summary.md (and, with
// --report, the HTML report) as a run.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "report_command.hpp"

namespace travel::cli {

struct EvalArguments {
  std::filesystem::path predictions;
  std::filesystem::path data = "../shared/data";
  std::string split = "val_seen";
  std::string task = "r2r";  // r2r | reverie
  std::vector<std::string> scans;
  std::filesystem::path out;
  std::optional<std::filesystem::path> report;
  ReportSelection report_selection;
  bool ignore_unknown = false;
};

void add_eval_options(CLI::App& command, EvalArguments& args);
// 0: every episode had a trajectory; 1: some were missing (scored as never moved); 2: an
// instr_id that is no episode of the split (without --ignore-unknown), or a file that cannot be read.
int eval_command(const EvalArguments& args);

}  // namespace travel::cli
