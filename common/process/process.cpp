#include "common/process/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>
#include <utility>

#include "common/core/error.hpp"

namespace travel::deploy {

namespace {

ExitStatus from_wait_status(int status) {
  ExitStatus out;
  if (WIFSIGNALED(status)) {
    out.signaled = true;
    out.signal = WTERMSIG(status);
  } else {
    out.code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  }
  return out;
}

// Only async-signal-safe calls between fork and exec: the parent may have threads.
[[noreturn]] void exec_child(const SpawnOptions& options, pid_t parent, int stdout_write, int log_fd, int error_write,
                             char* const* argv) {
  auto fail = [&](int error) {
    [[maybe_unused]] auto written = ::write(error_write, &error, sizeof error);
    ::_exit(127);
  };
  if (options.own_process_group && ::setpgid(0, 0) != 0) fail(errno);
  if (options.parent_death_signal != 0) {
    if (::prctl(PR_SET_PDEATHSIG, options.parent_death_signal) != 0) fail(errno);
    if (::getppid() != parent) ::_exit(1);  // the parent died before prctl took hold
  }
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  for (int signal_number : {SIGINT, SIGTERM, SIGPIPE, SIGCHLD}) ::signal(signal_number, SIG_DFL);
  if (::dup2(stdout_write, STDOUT_FILENO) < 0) fail(errno);
  if (log_fd >= 0 && ::dup2(log_fd, STDERR_FILENO) < 0) fail(errno);
  int devnull = ::open("/dev/null", O_RDONLY);
  if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
  ::execv(options.executable.c_str(), argv);
  fail(errno);
  ::_exit(127);  // not reached: fail exits, but the lambda cannot say so
}

}  // namespace

std::string ExitStatus::describe() const {
  if (signaled) return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exited with status " + std::to_string(code);
}

Process Process::spawn(const SpawnOptions& options) {
  std::vector<std::string> storage{options.executable};
  storage.insert(storage.end(), options.args.begin(), options.args.end());
  std::vector<char*> argv;
  for (auto& arg : storage) argv.push_back(arg.data());
  argv.push_back(nullptr);

  int log_fd = -1;
  if (!options.log_file.empty()) {
    if (options.log_file.has_parent_path()) std::filesystem::create_directories(options.log_file.parent_path());
    log_fd = ::open(options.log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0)
      throw Error("could not open log file " + options.log_file.string() + ": " + std::strerror(errno));
  }
  int out[2], error_pipe[2];
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(error_pipe, O_CLOEXEC) != 0) {
    if (log_fd >= 0) ::close(log_fd);
    throw Error(std::string("pipe failed: ") + std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) exec_child(options, parent, out[1], log_fd, error_pipe[1], argv.data());
  const int fork_errno = errno;
  ::close(out[1]);
  ::close(error_pipe[1]);
  if (log_fd >= 0) ::close(log_fd);
  if (pid < 0) {
    ::close(out[0]);
    ::close(error_pipe[0]);
    throw Error("could not fork for " + options.executable + ": " + std::strerror(fork_errno));
  }
  // The error pipe closes on a successful exec; otherwise it carries the child's errno.
  int child_errno = 0;
  ssize_t got;
  do got = ::read(error_pipe[0], &child_errno, sizeof child_errno);
  while (got < 0 && errno == EINTR);
  ::close(error_pipe[0]);
  if (got == static_cast<ssize_t>(sizeof child_errno)) {
    ::close(out[0]);
    ::waitpid(pid, nullptr, 0);
    throw Error("could not start " + options.executable + ": " + std::strerror(child_errno) +
                " (is it built, and is --bin-dir right?)");
  }
  return Process(pid, out[0]);
}

Process::Process(Process&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)),
      stdout_fd_(std::exchange(other.stdout_fd_, -1)),
      buffer_(std::move(other.buffer_)) {}

Process& Process::operator=(Process&& other) noexcept {
  if (this != &other) {
    kill_and_reap();
    close_stdout();
    pid_ = std::exchange(other.pid_, -1);
    stdout_fd_ = std::exchange(other.stdout_fd_, -1);
    buffer_ = std::move(other.buffer_);
  }
  return *this;
}

Process::~Process() {
  kill_and_reap();
  close_stdout();
}

std::optional<std::string> Process::take_line() {
  const auto newline = buffer_.find('\n');
  if (newline == std::string::npos) return std::nullopt;
  std::string line = buffer_.substr(0, newline);
  buffer_.erase(0, newline + 1);
  return line;
}

std::optional<std::string> Process::read_line(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (auto line = take_line()) return line;
    if (stdout_fd_ < 0) return std::nullopt;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd item{stdout_fd_, POLLIN, 0};
    const int ready = ::poll(&item, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return std::nullopt;
    // One read: poll said there is data (or end of file), so this does not block.
    char chunk[4096];
    const ssize_t got = ::read(stdout_fd_, chunk, sizeof chunk);
    if (got > 0) buffer_.append(chunk, static_cast<size_t>(got));
    else if (!(got < 0 && errno == EINTR)) close_stdout();
  }
}

std::vector<std::string> Process::read_available_lines() {
  std::vector<std::string> lines;
  if (stdout_fd_ >= 0) {
    pollfd item{stdout_fd_, POLLIN, 0};
    if (::poll(&item, 1, 0) > 0) {
      char chunk[4096];
      const ssize_t got = ::read(stdout_fd_, chunk, sizeof chunk);
      if (got > 0) buffer_.append(chunk, static_cast<size_t>(got));
      else if (!(got < 0 && errno == EINTR)) close_stdout();
    }
  }
  while (auto line = take_line()) lines.push_back(std::move(*line));
  if (stdout_fd_ < 0 && !buffer_.empty()) lines.push_back(std::exchange(buffer_, {}));  // unterminated tail
  return lines;
}

void Process::signal(int signal_number) const {
  if (pid_ > 0) ::kill(pid_, signal_number);
}

std::optional<ExitStatus> Process::try_reap() {
  if (pid_ <= 0) return std::nullopt;
  int status = 0;
  const pid_t done = ::waitpid(pid_, &status, WNOHANG);
  if (done != pid_) return std::nullopt;
  pid_ = -1;
  return from_wait_status(status);
}

std::optional<ExitStatus> Process::wait_for(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (pid_ > 0) {
    if (auto status = try_reap()) return status;
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return std::nullopt;
}

ExitStatus Process::terminate(std::chrono::milliseconds grace) {
  if (pid_ <= 0) return {};
  signal(SIGTERM);
  if (auto status = wait_for(grace)) return *status;
  signal(SIGKILL);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  return from_wait_status(status);
}

void Process::close_stdout() noexcept {
  if (stdout_fd_ >= 0) ::close(stdout_fd_);
  stdout_fd_ = -1;
}

void Process::kill_and_reap() noexcept {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

}  // namespace travel::deploy
