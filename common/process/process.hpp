#pragma once
// One child process as the launcher and `travel run --mode services` hold it: forked and exec'd
// with its stdout on a pipe (read line by line, with a timeout) and its stderr appended to a log
// file, in a process group of its own (so a Ctrl-C on the terminal reaches only the parent, which
// then stops its children in order) and sent `parent_death_signal` should the parent die first,
// so no child outlives a killed launcher. Destroying a Process that still runs kills it (SIGKILL)
// and reaps it.
//
//   auto broker = travel::deploy::Process::spawn({.executable = "build/bin/travel-broker",
//                                                 .args = {"--bind", "tcp://127.0.0.1:*"},
//                                                 .log_file = "out/logs/broker.log"});
//   auto line = broker.read_line(std::chrono::seconds(10));  // "listening tcp://127.0.0.1:40123"
#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace travel::deploy {

struct SpawnOptions {
  std::string executable;  // a path; not looked up in PATH
  std::vector<std::string> args;
  std::filesystem::path log_file;  // the child's stderr, appended; empty: the parent's stderr
  bool own_process_group = true;
  int parent_death_signal = SIGTERM;  // 0: none
};

// How a child ended.
struct ExitStatus {
  int code = 0;    // exit code when !signaled
  int signal = 0;  // the signal that ended it, when signaled
  bool signaled = false;

  [[nodiscard]] bool success() const { return !signaled && code == 0; }
  // "exited with status 2", "killed by signal 9 (Killed)"
  [[nodiscard]] std::string describe() const;
};

class Process {
 public:
  // Throws travel::Error naming the executable when it cannot be started (missing, not
  // executable: the exec failure is reported through a close-on-exec pipe, not guessed).
  static Process spawn(const SpawnOptions& options);

  Process() = default;
  Process(Process&& other) noexcept;
  Process& operator=(Process&& other) noexcept;
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process();

  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] bool running() const { return pid_ > 0; }
  // The read end of the child's stdout, for poll(); -1 once it has closed.
  [[nodiscard]] int stdout_fd() const { return stdout_fd_; }

  // The next complete stdout line (without its newline), waiting up to `timeout`; nothing when
  // none came in time or stdout closed.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  // Reads what is there without blocking and returns the complete lines it finished.
  std::vector<std::string> read_available_lines();

  // Sends a signal to the child (not to its group); no-op once it has been reaped.
  void signal(int signal_number) const;
  // Reaps the child if it has ended; its status then, else nothing.
  std::optional<ExitStatus> try_reap();
  // Waits up to `timeout` for the child to end.
  std::optional<ExitStatus> wait_for(std::chrono::milliseconds timeout);
  // SIGTERM, then SIGKILL if it is still running after `grace`; returns how it ended.
  ExitStatus terminate(std::chrono::milliseconds grace);

 private:
  Process(pid_t pid, int stdout_fd) : pid_(pid), stdout_fd_(stdout_fd) {}
  std::optional<std::string> take_line();
  void close_stdout() noexcept;
  void kill_and_reap() noexcept;

  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::string buffer_;
};

}  // namespace travel::deploy
