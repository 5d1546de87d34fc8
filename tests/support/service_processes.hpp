#pragma once
// The whole service pipeline as child processes, for integration tests: a demo world, a config
// with fast heartbeats on 127.0.0.1 ephemeral ports, travel-launch started from it (and waited
// for until it prints "ready coordinator=..."), the travel CLI run to completion, and the few
// facts a test reads back from the process logs.
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/config/config.hpp"
#include "common/core/cache_file.hpp"
#include "tests/support/broker_processes.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel::testing {

// The converted GloVe vectors the embedded backends need, or empty when setup.sh has not
// fetched them on this machine.
inline std::filesystem::path glove_file() {
  const auto file = travel::default_cache_dir() / "glove-6B-100d.bin";
  return std::filesystem::exists(file) ? file : std::filesystem::path();
}

#define TRAVEL_SKIP_WITHOUT_GLOVE()                                                                          \
  if (::travel::testing::glove_file().empty())                                                               \
  GTEST_SKIP() << "no GloVe vectors at " << (::travel::default_cache_dir() / "glove-6B-100d.bin").string() \
               << ": run setup.sh (the embedded backends need them)"

// Generates the demo world (tools/demo_world/make_demo_world.py) under `dir`; its data root.
inline std::filesystem::path make_demo_world(const TempDir& dir) {
  const auto world = dir.path() / "world";
  const std::string command = "python3 '" + std::string(TRAVEL_SOURCE_DIR) + "/tools/demo_world/make_demo_world.py' '" +
                              world.string() + "' > '" + dir.file("make_demo_world.log") + "' 2>&1";
  if (std::system(command.c_str()) != 0)
    throw std::runtime_error("make_demo_world.py failed: " + read_text_file(dir.file("make_demo_world.log")));
  return world;
}

struct ServicesSetup {
  std::filesystem::path data_root;
  std::string workers = "{landmarks: 1, retrieval: 1, paths: 1, grounding: 2, alignment: 1}";
  int heartbeat_ms = 200;
  int liveness = 3;
  int request_timeout_ms = 2000;
  int request_retries = 3;
  int window = 8;
  std::string grounding_backend = "{kind: embedded, threshold: 0.6}";
  // The built-in default method (all_nodes hypotheses, combined ranking, graded grounding):
  // what the fault tests drive through the services. `{hypotheses: top_k, ranking: alignment}`
  // is the paper's.
  std::string method = "{top_k: 3, repeats: 3, seed: 0, success_ndtw: 0.87}";
};

// A config of embedded backends whose services bind 127.0.0.1 ephemeral ports.
inline std::filesystem::path write_services_config(const TempDir& dir, const ServicesSetup& c) {
  const std::string yaml =
      "data_root: " + c.data_root.string() +
      "\nsplit: val_seen\nmap: connectivity\n"
      "method: " + c.method + "\n"
      "backends:\n  landmarks: {kind: embedded}\n  retrieval: {kind: embedded}\n"
      "  grounding: " + c.grounding_backend + "\n"
      "services:\n  broker: tcp://127.0.0.1:*\n  coordinator: tcp://127.0.0.1:*\n"
      "  workers: " + c.workers + "\n  heartbeat_ms: " + std::to_string(c.heartbeat_ms) +
      "\n  liveness: " + std::to_string(c.liveness) + "\n  request_timeout_ms: " + std::to_string(c.request_timeout_ms) +
      "\n  request_retries: " + std::to_string(c.request_retries) + "\n  window: " + std::to_string(c.window) +
      "\n  log_dir: " + dir.file("logs") + "\n  journal_dir: " + dir.file("journals") + "\n";
  return dir.write("services.yaml", yaml);
}

struct LaunchedServices {
  ChildProcess launcher;
  std::string coordinator;  // "tcp://127.0.0.1:40123"
  std::string broker;       // from the broker's ready line in the launcher's log
  std::filesystem::path log_dir;
  std::string launcher_log;

  [[nodiscard]] std::string log(const std::string& process) const {
    return read_text_file((log_dir / (process + ".log")).string());
  }
  // The pid the launcher reported for a process ("grounding-0: ready (pid 1234)").
  [[nodiscard]] std::optional<pid_t> pid_of(const std::string& process) const {
    const std::regex ready(process + ": ready \\(pid ([0-9]+)\\)");
    std::smatch match;
    const std::string text = read_text_file(launcher_log);
    std::optional<pid_t> pid;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), ready); it != std::sregex_iterator(); ++it)
      pid = static_cast<pid_t>(std::stol((*it)[1]));
    return pid;
  }
  // SIGTERM and wait: the launcher stops every process, which then logs its counters.
  std::optional<int> stop(std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
    launcher.signal(SIGTERM);
    return launcher.wait(timeout);
  }
};

inline LaunchedServices launch_services(const TempDir& dir, const std::filesystem::path& config,
                                        std::vector<std::string> extra_args = {},
                                        const std::string& log_name = "launcher.log") {
  std::vector<std::string> args{"--config", config.string(), "--log-dir", dir.file("logs"), "--bin-dir", TRAVEL_BIN_DIR};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  LaunchedServices launched;
  launched.launcher_log = dir.file(log_name);
  launched.log_dir = dir.file("logs");
  launched.launcher = ChildProcess::spawn(bin_path("travel-launch"), args, {launched.launcher_log});
  const auto line = launched.launcher.read_line(std::chrono::seconds(90));
  const std::string prefix = "ready coordinator=";
  if (!line || !line->starts_with(prefix))
    throw std::runtime_error("travel-launch did not report ready; its log:\n" + read_text_file(launched.launcher_log));
  launched.coordinator = line->substr(prefix.size());
  const std::regex broker_ready("broker: ready \\(pid [0-9]+\\): (\\S+)");
  std::smatch match;
  const std::string text = read_text_file(launched.launcher_log);
  if (std::regex_search(text, match, broker_ready)) launched.broker = match[1];
  return launched;
}

struct CliResult {
  int status = -1;     // exit status, -signal, or -1000 when it ran past the timeout
  std::string stdout;  // every line it printed on stdout
  std::string stderr;  // the content of the stderr file

  // Both: the travel CLI logs through spdlog's default logger, which writes to stdout.
  [[nodiscard]] std::string output() const { return stdout + stderr; }
};

// Drains a running travel CLI process to its end.
inline CliResult finish_travel(ChildProcess& process, const std::string& stderr_path,
                               std::chrono::seconds timeout = std::chrono::seconds(240)) {
  CliResult result;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    while (auto line = process.read_line(std::chrono::milliseconds(50))) result.stdout += *line + "\n";
    if (auto status = process.wait(std::chrono::milliseconds(0))) {
      result.status = *status;
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      result.status = -1000;
      break;
    }
  }
  result.stderr = read_text_file(stderr_path);
  return result;
}

// Runs the travel CLI to its end, its stderr kept in `stderr_path`.
inline CliResult run_travel(const std::vector<std::string>& args, const std::string& stderr_path,
                            std::chrono::seconds timeout = std::chrono::seconds(240)) {
  auto process = ChildProcess::spawn(bin_path("travel"), args, {stderr_path});
  return finish_travel(process, stderr_path, timeout);
}

// The request count a stage worker logged when it stopped ("stopped after 12 requests").
inline std::optional<int> requests_served(const std::string& log_text) {
  const std::regex stopped("stopped after ([0-9]+) requests");
  std::smatch match;
  std::optional<int> served;
  for (auto it = std::sregex_iterator(log_text.begin(), log_text.end(), stopped); it != std::sregex_iterator(); ++it)
    served = served.value_or(0) + std::stoi((*it)[1]);
  return served;
}

inline std::vector<std::string> read_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace travel::testing
