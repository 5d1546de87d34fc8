// travel-launch: starts the whole service pipeline on this host from one config — the broker,
// the evaluator, N workers of each stage service and the coordinator — logs each process to
// <log dir>/<name>.log, restarts a process that crashes (with a backoff, logged and counted) and
// stops everything in order on SIGINT/SIGTERM (coordinator, then workers and evaluator, then the
// broker; SIGKILL after the grace period). Prints "ready coordinator=<endpoint>" on stdout once
// every process has said it serves; clients then submit with `travel submit --coordinator`.
//
//   travel-launch --config configs/local.yaml --workers grounding=4
//   travel-launch --config configs/local.yaml --ipc-dir /tmp/travel-1   # private ipc:// endpoints
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>

#include "common/config/config.hpp"
#include "common/core/error.hpp"
#include "common/process/process_supervisor.hpp"
#include "common/core/option_text.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

volatile sig_atomic_t g_signal = 0;

void on_termination_signal(int signal_number) { g_signal = signal_number; }

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_termination_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: poll() returns at once with EINTR
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

// "grounding=4,paths=2" (already split at the commas) over the config's counts.
std::map<std::string, int> worker_counts(std::map<std::string, int> counts, const std::vector<std::string>& overrides,
                                         const std::vector<std::string>& used) {
  for (const auto& item : overrides) {
    const auto equals = item.find('=');
    const std::string service = item.substr(0, equals);
    if (equals == std::string::npos || std::find(travel::kStageServices.begin(), travel::kStageServices.end(), service) == travel::kStageServices.end())
      throw travel::Error("--workers: '" + item + "' is not SERVICE=COUNT with SERVICE one of landmarks, retrieval, paths, grounding, alignment, rating");
    try {
      size_t used = 0;
      const int count = std::stoi(item.substr(equals + 1), &used);
      if (used != item.size() - equals - 1 || count < 0) throw std::invalid_argument("count");
      counts[service] = count;
    } catch (const std::exception&) {
      throw travel::Error("--workers: '" + item + "' needs a count of 0 or more after '='");
    }
  }
  for (const auto& service : used)
    if (counts[service] < 1)
      spdlog::warn("no {} worker: episodes wait until one registers with the broker", service);
  return counts;
}

fs::path own_directory() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::current_path() : self.parent_path();
}

std::string tail_of(const fs::path& file, size_t lines) {
  std::ifstream in(file);
  std::vector<std::string> kept;
  for (std::string line; std::getline(in, line);) {
    kept.push_back(line);
    if (kept.size() > lines) kept.erase(kept.begin());
  }
  std::string text;
  for (const auto& l : kept) text += "\n    " + l;
  return text;
}

struct Arguments {
  fs::path config = "configs/local.yaml";
  std::optional<fs::path> data;
  std::optional<std::string> map;
  std::optional<fs::path> ipc_dir;
  std::vector<std::string> workers;
  std::optional<fs::path> log_dir;
  std::optional<fs::path> bin_dir;
  std::optional<std::string> log_level;
  int start_timeout_s = 120;
  int grace_ms = 5000;
};

int launch(const Arguments& args) {
  const fs::path config_file = fs::absolute(travel::resolve_project_file(args.config));
  const travel::Config config = travel::load_config(config_file);
  std::string broker_endpoint = config.services.broker;
  std::string coordinator_endpoint = config.services.coordinator;
  if (args.ipc_dir) {
    const fs::path dir = fs::absolute(*args.ipc_dir);
    fs::create_directories(dir);
    broker_endpoint = "ipc://" + (dir / "broker.ipc").string();
    coordinator_endpoint = "ipc://" + (dir / "coordinator.ipc").string();
    // The evaluator is reached through the broker, as service "evaluator"; it binds nothing.
  }
  const std::vector<std::string> services = travel::stage_services_for(config.method.ranking);
  const auto counts = worker_counts(config.services.workers, args.workers, services);
  const fs::path log_dir = fs::absolute(args.log_dir.value_or(config.services.log_dir));
  const fs::path bin_dir = args.bin_dir.value_or(own_directory());

  std::vector<std::string> common{"--config", config_file.string()};
  if (args.log_level) common.insert(common.end(), {"--log-level", *args.log_level});
  std::vector<std::string> data_args;  // the coordinator reads the train split's length prior
  if (args.data) data_args = {"--data", fs::absolute(*args.data).string()};
  std::vector<std::string> world_args = data_args;  // for the processes that load the world
  if (args.map) world_args.insert(world_args.end(), {"--map", *args.map});
  auto join = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  auto exe = [&](const std::string& name) { return (bin_dir / name).string(); };
  // The broker takes no config: its CURVE files come as flags (the others read the config).
  std::vector<std::string> broker_security;
  if (const auto& s = config.services.security; !s.secret_key.empty()) {
    broker_security = {"--secret-key", fs::absolute(s.secret_key).string()};
    if (!s.allow_list.empty()) broker_security.insert(broker_security.end(), {"--allow-list", fs::absolute(s.allow_list).string()});
  }

  // Heartbeats, and how long a request waits on a stalled worker or a service without workers.
  const auto& timing = config.services;
  const std::vector<std::string> broker_timing{
      "--heartbeat-ms", std::to_string(timing.heartbeat_ms), "--liveness", std::to_string(timing.liveness),
      "--stall-timeout-ms", std::to_string(timing.request_timeout_ms), "--unserved-timeout-ms",
      std::to_string(static_cast<long long>(timing.request_timeout_ms) * std::max(1, timing.request_retries)),
      "--max-redeliveries", std::to_string(timing.request_retries)};

  travel::deploy::ProcessSupervisor supervisor({.log_dir = log_dir, .stop_grace = std::chrono::milliseconds(args.grace_ms)});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(args.start_timeout_s);
  // Waits until `done()` or a failure, a signal or the start timeout; false unless done.
  auto wait_until = [&](const std::function<bool()>& done, const std::string& what) {
    while (!done()) {
      if (g_signal) {
        spdlog::info("signal {} during start-up; stopping", static_cast<int>(g_signal));
        return false;
      }
      if (auto failure = supervisor.startup_failure()) {
        spdlog::error("{}", *failure);
        for (size_t id = 0; id < supervisor.size(); ++id)
          if (supervisor.pid(id) < 0 && !supervisor.ready(id))
            spdlog::error("last lines of {}:{}", supervisor.log_path(id).string(), tail_of(supervisor.log_path(id), 15));
        return false;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        std::string waiting;
        for (size_t id = 0; id < supervisor.size(); ++id)
          if (!supervisor.ready(id)) waiting += " " + supervisor.name(id);
        spdlog::error("{} not ready after {} s (still waiting for:{}); see the logs in {}", what, args.start_timeout_s,
                      waiting, log_dir.string());
        return false;
      }
      supervisor.poll(100ms);
    }
    return true;
  };
  auto shut_down = [&](int code) {
    supervisor.stop_all();
    for (size_t id = 0; id < supervisor.size(); ++id)
      if (supervisor.restarts(id) > 0) spdlog::info("{} was restarted {} time(s)", supervisor.name(id), supervisor.restarts(id));
    spdlog::info("all processes stopped ({} restarts in all)", supervisor.total_restarts());
    return code;
  };

  // The broker first: everything else connects to it, and with port * only it knows the port.
  const auto broker = supervisor.start({.name = "broker",
                                        .executable = exe("travel-broker"),
                                        .args = join(join(join({"--bind", broker_endpoint}, broker_timing),
                                                          broker_security),
                                                     args.log_level ? std::vector<std::string>{"--log-level", *args.log_level}
                                                                    : std::vector<std::string>{}),
                                        .ready_prefix = "listening ",
                                        .stop_order = 2});
  if (!wait_until([&] { return supervisor.ready(broker); }, "the broker")) return shut_down(1);
  const std::string broker_bound = supervisor.ready_text(broker);
  {
    std::vector<std::string> restart = join({"--bind", broker_bound}, broker_timing);
    if (args.log_level) restart.insert(restart.end(), {"--log-level", *args.log_level});
    supervisor.set_restart_args(broker, join(restart, broker_security));
  }
  const std::vector<std::string> via_broker{"--broker", broker_bound};

  supervisor.start({.name = "evaluator",
                    .executable = exe("travel-evaluator"),
                    .args = join(join(common, via_broker), world_args),
                    .ready_prefix = "started ",
                    .stop_order = 1});
  for (const auto& service : services)
    for (int i = 0; i < counts.at(service); ++i)
      supervisor.start({.name = service + "-" + std::to_string(i),
                        .executable = exe("travel-" + service),
                        .args = join(join(common, via_broker), world_args),
                        .ready_prefix = "started ",
                        .stop_order = 1});
  const auto coordinator = supervisor.start({.name = "coordinator",
                                             .executable = exe("travel-coordinator"),
                                             .args = join(join(join(common, via_broker), data_args), {"--bind", coordinator_endpoint}),
                                             .ready_prefix = "listening ",
                                             .stop_order = 0});
  if (!wait_until([&] { return supervisor.all_ready(); }, "the services")) return shut_down(1);
  const std::string coordinator_bound = supervisor.ready_text(coordinator);
  supervisor.set_restart_args(coordinator, join(join(join(common, via_broker), data_args), {"--bind", coordinator_bound}));

  spdlog::info("ready: {} processes, broker {}, coordinator {}, logs in {}", supervisor.size(), broker_bound,
               coordinator_bound, log_dir.string());
  std::cout << "ready coordinator=" << coordinator_bound << std::endl;

  while (!g_signal) supervisor.poll(1000ms);
  spdlog::info("signal {} received; stopping {} processes", static_cast<int>(g_signal), supervisor.size());
  return shut_down(0);
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  CLI::App app{"travel-launch: starts broker, evaluator, stage workers and coordinator, and keeps them running"};
  app.add_option("--config", args.config, travel::option_text::kConfig)
      ->capture_default_str();
  app.add_option("--data", args.data, std::string(travel::option_text::kData) + "; passed to the workers and the evaluator");
  app.add_option("--map", args.map, travel::option_text::kMap);
  app.add_option("--ipc-dir", args.ipc_dir,
                 "use ipc://DIR/broker.ipc and ipc://DIR/coordinator.ipc instead of the config's endpoints");
  app.add_option("--workers", args.workers, "workers per service over the config's, e.g. grounding=4,paths=2")
      ->delimiter(',');
  app.add_option("--log-dir", args.log_dir, "one <process>.log per process here (default: the config's services.log_dir)");
  app.add_option("--bin-dir", args.bin_dir, "where the travel-* executables are (default: beside travel-launch)");
  app.add_option("--log-level", args.log_level, std::string(travel::option_text::kLogLevel) + "; passed to every process")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--start-timeout-s", args.start_timeout_s, "give up when not every process is ready by then")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--grace-ms", args.grace_ms, "SIGTERM to SIGKILL when stopping")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  spdlog::set_default_logger(spdlog::stderr_color_mt("travel-launch"));
  if (args.log_level) spdlog::set_level(spdlog::level::from_str(*args.log_level));
  install_signal_handlers();
  try {
    return launch(args);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
