#pragma once
// Keeps a set of named child processes running: each logs to <log_dir>/<name>.log (stderr, plus
// its stdout lines once it has said it is ready), a process that exits while it should run is
// restarted after a backoff that doubles with each quick crash, and stop_all() ends them in
// order (SIGTERM, then SIGKILL after the grace period). A process that exits before it ever
// reported ready is not restarted but reported by startup_failure(): a broken config or binary
// would otherwise be restarted forever. Single-threaded: call poll() from one loop.
//
//   ProcessSupervisor supervisor({.log_dir = "out/logs"});
//   auto broker = supervisor.start({.name = "broker", .executable = bin / "travel-broker",
//                                   .args = {"--bind", "tcp://127.0.0.1:*"}, .ready_prefix = "listening "});
//   while (!supervisor.ready(broker)) supervisor.poll(100ms);
//   std::string endpoint = supervisor.ready_text(broker);  // "tcp://127.0.0.1:40123"
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/process/process.hpp"

namespace travel::deploy {

struct ProcessSpec {
  std::string name;  // unique; also the log file's stem
  std::string executable;
  std::vector<std::string> args;
  std::string ready_prefix;  // the first stdout line starting with this says the process serves
  int stop_order = 0;        // stop_all() stops lower values first, a group at a time
};

struct SupervisorOptions {
  std::filesystem::path log_dir = "out/logs";
  std::chrono::milliseconds restart_backoff{250};       // before the first restart
  std::chrono::milliseconds max_restart_backoff{8000};  // the doubling stops here
  std::chrono::milliseconds stable_after{10000};        // a run this long resets the backoff
  std::chrono::milliseconds stop_grace{5000};           // SIGTERM to SIGKILL
};

class ProcessSupervisor {
 public:
  using Id = std::size_t;

  explicit ProcessSupervisor(SupervisorOptions options);
  ~ProcessSupervisor();  // stop_all()
  ProcessSupervisor(const ProcessSupervisor&) = delete;
  ProcessSupervisor& operator=(const ProcessSupervisor&) = delete;

  // Starts the process at once; throws travel::Error when it cannot be spawned.
  Id start(ProcessSpec spec);
  // The arguments later restarts use (e.g. the resolved endpoint instead of port *).
  void set_restart_args(Id id, std::vector<std::string> args);

  // Reads the children's output, reaps the ones that ended and restarts those whose backoff has
  // passed. Waits at most `timeout`; returns early when output arrives or a signal interrupts.
  void poll(std::chrono::milliseconds timeout);

  [[nodiscard]] bool ready(Id id) const;
  [[nodiscard]] bool all_ready() const;
  // The ready line without its prefix (e.g. the bound endpoint), from the latest start.
  [[nodiscard]] const std::string& ready_text(Id id) const;
  // "<name> exited with status 2 before it was ready; see <log>", for the first such process.
  [[nodiscard]] std::optional<std::string> startup_failure() const;

  [[nodiscard]] const std::string& name(Id id) const;
  [[nodiscard]] pid_t pid(Id id) const;  // -1 while it is down
  [[nodiscard]] std::filesystem::path log_path(Id id) const;
  [[nodiscard]] int restarts(Id id) const;
  [[nodiscard]] int total_restarts() const;
  [[nodiscard]] std::size_t size() const { return managed_.size(); }

  // Stops every process, in stop_order groups; no restarts afterwards. Idempotent.
  void stop_all();

 private:
  using Clock = std::chrono::steady_clock;
  struct Managed {
    ProcessSpec spec;
    std::vector<std::string> restart_args;
    Process process;
    bool ready = false;
    bool ever_ready = false;
    bool failed = false;  // ended before it was ever ready; not restarted
    std::string ready_text;
    std::string failure;
    int restarts = 0;
    int quick_crashes = 0;
    Clock::time_point started{};
    std::optional<Clock::time_point> restart_due;
  };

  void spawn(Managed& managed, const std::vector<std::string>& args);
  void handle_lines(Managed& managed);
  void handle_exit(Managed& managed, const ExitStatus& status);
  void note(const Managed& managed, const std::string& line) const;  // into the child's log
  std::filesystem::path log_path_of(const Managed& managed) const;

  SupervisorOptions options_;
  std::vector<Managed> managed_;
  bool stopping_ = false;
};

}  // namespace travel::deploy
