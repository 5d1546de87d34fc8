#pragma once
// `travel submit`: the client of the service pipeline (common/run/coordinator_run.hpp). Opens a
// run at the coordinator, streams the episodes in, writes each finished episode's record into
// --out on this host as it comes (a progress bar on a terminal, plain lines otherwise), closes
// the run and writes its summary. A coordinator that is restarted meanwhile is waited for.
// Exit status: 0 all episodes ok, 1 some ended in error (or the summary could not be made), 2
// usage or connection problems (a coordinator silent, or gone, for --timeout-s).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/net/security_flags.hpp"

namespace travel::cli {

struct SubmitArguments {
  std::string coordinator;
  std::optional<std::filesystem::path> episodes;  // an R2R JSON file
  std::optional<std::filesystem::path> data;      // or a data root and a split
  std::string split = "val_seen";
  std::optional<std::string> task;  // r2r | reverie; unset: --data reads R2R, --episodes tells by its fields
  std::vector<std::string> scans;
  std::filesystem::path out = "out/run";
  std::optional<std::string> evaluator_out;  // the evaluator also writes the run there, on its host
  std::string run_id;  // empty: <host>-<pid>-<unix ms>
  int timeout_s = 60;
  net::SecurityFlags security;  // CURVE to a coordinator off loopback
};

void add_submit_options(CLI::App& command, SubmitArguments& args);
int submit_command(const SubmitArguments& args);

}  // namespace travel::cli
