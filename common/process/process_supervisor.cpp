#include "common/process/process_supervisor.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <set>

#include "common/core/error.hpp"

namespace travel::deploy {

namespace {

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &local);
  return text;
}

}  // namespace

ProcessSupervisor::ProcessSupervisor(SupervisorOptions options) : options_(std::move(options)) {
  std::filesystem::create_directories(options_.log_dir);
}

ProcessSupervisor::~ProcessSupervisor() { stop_all(); }

ProcessSupervisor::Id ProcessSupervisor::start(ProcessSpec spec) {
  for (const auto& m : managed_)
    if (m.spec.name == spec.name) throw Error("two processes named '" + spec.name + "'");
  Managed managed;
  managed.restart_args = spec.args;
  managed.spec = std::move(spec);
  spawn(managed, managed.spec.args);
  managed_.push_back(std::move(managed));
  return managed_.size() - 1;
}

void ProcessSupervisor::set_restart_args(Id id, std::vector<std::string> args) {
  managed_.at(id).restart_args = std::move(args);
}

void ProcessSupervisor::spawn(Managed& managed, const std::vector<std::string>& args) {
  std::string command = managed.spec.executable;
  for (const auto& a : args) command += " " + a;
  note(managed, "starting: " + command);
  managed.process = Process::spawn({.executable = managed.spec.executable,
                                    .args = args,
                                    .log_file = log_path_of(managed),
                                    .own_process_group = true,
                                    .parent_death_signal = SIGTERM});
  managed.ready = false;
  managed.ready_text.clear();
  managed.started = Clock::now();
  managed.restart_due.reset();
  spdlog::debug("{}: started, pid {}", managed.spec.name, managed.process.pid());
}

std::filesystem::path ProcessSupervisor::log_path_of(const Managed& managed) const {
  return options_.log_dir / (managed.spec.name + ".log");
}

void ProcessSupervisor::note(const Managed& managed, const std::string& line) const {
  std::ofstream(log_path_of(managed), std::ios::app) << "[" << timestamp() << "] [travel-launch] " << line << "\n";
}

void ProcessSupervisor::handle_lines(Managed& managed) {
  for (auto& line : managed.process.read_available_lines()) {
    if (!managed.ready && line.rfind(managed.spec.ready_prefix, 0) == 0) {
      managed.ready = managed.ever_ready = true;
      managed.ready_text = line.substr(managed.spec.ready_prefix.size());
      spdlog::info("{}: ready (pid {}){}", managed.spec.name, managed.process.pid(),
                   managed.ready_text.empty() ? "" : ": " + managed.ready_text);
      continue;
    }
    note(managed, "stdout: " + line);
  }
}

void ProcessSupervisor::handle_exit(Managed& managed, const ExitStatus& status) {
  handle_lines(managed);  // whatever it printed last
  managed.ready = false;
  const auto ran = Clock::now() - managed.started;
  if (!managed.ever_ready) {
    managed.failed = true;
    managed.failure = managed.spec.name + " " + status.describe() + " before it was ready; see " +
                      log_path_of(managed).string();
    note(managed, status.describe() + " before it was ready; not restarted");
    spdlog::error("{}", managed.failure);
    return;
  }
  managed.quick_crashes = ran >= options_.stable_after ? 0 : managed.quick_crashes + 1;
  auto backoff = options_.restart_backoff * (1 << std::min(managed.quick_crashes > 0 ? managed.quick_crashes - 1 : 0, 10));
  backoff = std::min(backoff, options_.max_restart_backoff);
  managed.restart_due = Clock::now() + backoff;
  ++managed.restarts;
  const std::string what = status.describe() + "; restart #" + std::to_string(managed.restarts) + " in " +
                           std::to_string(backoff.count()) + " ms";
  note(managed, what);
  spdlog::warn("{}: {}", managed.spec.name, what);
}

void ProcessSupervisor::poll(std::chrono::milliseconds timeout) {
  // Wake for the next due restart, and at least every 100 ms to reap exits (no SIGCHLD handler).
  auto wait = std::min(timeout, std::chrono::milliseconds(100));
  const auto now = Clock::now();
  for (const auto& m : managed_)
    if (m.restart_due)
      wait = std::min(wait, std::max(std::chrono::milliseconds(0),
                                     std::chrono::ceil<std::chrono::milliseconds>(*m.restart_due - now)));
  std::vector<pollfd> items;
  for (const auto& m : managed_)
    if (m.process.stdout_fd() >= 0) items.push_back({m.process.stdout_fd(), POLLIN, 0});
  const int ready = ::poll(items.data(), items.size(), static_cast<int>(wait.count()));
  if (ready < 0 && errno != EINTR) spdlog::warn("poll failed: {}", std::strerror(errno));

  for (auto& m : managed_) {
    handle_lines(m);
    if (m.process.running()) {
      if (auto status = m.process.try_reap()) {
        if (stopping_) continue;
        handle_exit(m, *status);
      }
    } else if (!stopping_ && m.restart_due && Clock::now() >= *m.restart_due) {
      try {
        spawn(m, m.restart_args);
      } catch (const std::exception& e) {
        m.restart_due = Clock::now() + options_.max_restart_backoff;
        spdlog::error("{}: restart failed: {}", m.spec.name, e.what());
      }
    }
  }
}

bool ProcessSupervisor::ready(Id id) const { return managed_.at(id).ready; }

bool ProcessSupervisor::all_ready() const {
  return std::all_of(managed_.begin(), managed_.end(), [](const Managed& m) { return m.ready; });
}

const std::string& ProcessSupervisor::ready_text(Id id) const { return managed_.at(id).ready_text; }

std::optional<std::string> ProcessSupervisor::startup_failure() const {
  for (const auto& m : managed_)
    if (m.failed) return m.failure;
  return std::nullopt;
}

const std::string& ProcessSupervisor::name(Id id) const { return managed_.at(id).spec.name; }
pid_t ProcessSupervisor::pid(Id id) const { return managed_.at(id).process.pid(); }
std::filesystem::path ProcessSupervisor::log_path(Id id) const { return log_path_of(managed_.at(id)); }
int ProcessSupervisor::restarts(Id id) const { return managed_.at(id).restarts; }

int ProcessSupervisor::total_restarts() const {
  int total = 0;
  for (const auto& m : managed_) total += m.restarts;
  return total;
}

void ProcessSupervisor::stop_all() {
  if (stopping_ && std::none_of(managed_.begin(), managed_.end(), [](const Managed& m) { return m.process.running(); }))
    return;
  stopping_ = true;
  std::set<int> orders;
  for (const auto& m : managed_) orders.insert(m.spec.stop_order);
  for (int order : orders) {
    std::vector<Managed*> group;
    for (auto& m : managed_)
      if (m.spec.stop_order == order && m.process.running()) group.push_back(&m);
    for (auto* m : group) {
      note(*m, "stopping: SIGTERM");
      m->process.signal(SIGTERM);
    }
    const auto deadline = Clock::now() + options_.stop_grace;
    for (auto* m : group) {
      const auto left = std::max(std::chrono::milliseconds(0),
                                 std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
      auto status = m->process.wait_for(left);
      if (!status) {
        spdlog::warn("{}: still running {} ms after SIGTERM; SIGKILL", m->spec.name, options_.stop_grace.count());
        note(*m, "no exit within the grace period: SIGKILL");
        status = m->process.terminate(std::chrono::milliseconds(0));
      }
      handle_lines(*m);
      note(*m, "stopped: " + status->describe());
      spdlog::info("{}: stopped ({})", m->spec.name, status->describe());
      m->ready = false;
    }
  }
}

}  // namespace travel::deploy
