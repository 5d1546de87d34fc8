#pragma once
// `travel submit`: the client of the service pipeline. Opens a run at the coordinator, streams
// the episodes in while fewer than the coordinator's window are unfinished, counts one
// EpisodeDone per episode (a progress bar on a terminal, plain lines otherwise), closes the run
// and waits for its RunFinished. A coordinator that is restarted meanwhile is waited for: the run
// is opened again and what has no EpisodeDone yet is sent again. Exit status: 0 all episodes
// ok, 1 some ended in error (or the report could not be written), 2 usage or connection problems
// (a coordinator silent, or gone, for --timeout-s).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/domain/episode.hpp"
#include "common/net/curve.hpp"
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
  std::string run_id;  // empty: <host>-<pid>-<unix ms>
  int timeout_s = 60;
  net::SecurityFlags security;  // CURVE to a coordinator off loopback
};

void add_submit_options(CLI::App& command, SubmitArguments& args);
int submit_command(const SubmitArguments& args);

struct SubmitOptions {
  std::string run_id;
  std::filesystem::path out_dir;  // sent as given: make it absolute for a local evaluator
  // The coordinator may stay silent this long (no answer, no finished episode) before the
  // submission fails as unreachable.
  std::chrono::milliseconds silence_timeout{60000};
  std::string progress_label = "travel submit";
  size_t batch = 16;  // episodes per EpisodeBatch message, at most
  std::string split;  // descriptive: the evaluator writes it into summary.json
  net::CurveSecurity security;  // this client's key pair and the coordinator's public key, or plain
};

struct SubmitResult {
  uint64_t episodes = 0;
  uint64_t errors = 0;
  std::vector<std::pair<std::string, std::string>> failed;  // episode id, error
  std::string summary_json;
  std::string out_dir;
  bool report_written = true;
  std::string report_error;
  // Timing seen by the client: from sending the open to the RunFinished, and per finished
  // episode from sending its batch to its EpisodeDone (in the order they finished).
  double run_seconds = 0;
  std::vector<double> latency_seconds;
  uint64_t stage_requests = 0;  // RunFinished.stage_requests
  // Coordinator restarts survived: reconnections, episodes sent again, and per reconnection the
  // seconds from losing the connection to the run being accepted again.
  uint64_t reconnects = 0;
  uint64_t resubmitted = 0;
  std::vector<double> recovery_seconds;
};

// summary.json's timing block for a submission (timing_json over the client's latencies) plus
// requests_per_episode (stage requests, and the evaluator request, per episode).
nlohmann::json submission_timing(const SubmitResult& result, double wall_seconds);

// The client half of the run protocol. Throws travel::Error naming the endpoint when the
// coordinator cannot be reached, stays silent past the timeout or rejects the run.
SubmitResult submit_episodes(const std::string& coordinator, const std::vector<Episode>& episodes,
                             const SubmitOptions& options);

// "21 episodes (0 errors): nDTW 45.2, accuracy 14.3, SR 19.0, SPL 17.5 -> /abs/out"
std::string describe(const SubmitResult& result);

// Logs the failed episodes, prints describe() on stdout; the exit status (0 all ok, else 1).
int report_submission(const SubmitResult& result, size_t submitted);

// <host>-<pid>-<unix ms>: unique enough for runs that share a coordinator.
std::string default_run_id();

}  // namespace travel::cli
