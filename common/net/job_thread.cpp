#include "common/net/job_thread.hpp"

#include <pthread.h>
#include <signal.h>

#include <stdexcept>
#include <utility>

namespace travel::net {

// The thread starts with every asynchronous signal blocked: SIGTERM and the like go to the
// thread the process chose for them (TerminationSignalWatcher), whenever the worker was made.
JobThread::JobThread() {
  sigset_t asynchronous, previous;
  sigfillset(&asynchronous);
  for (int synchronous : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP, SIGABRT}) sigdelset(&asynchronous, synchronous);
  pthread_sigmask(SIG_BLOCK, &asynchronous, &previous);
  thread_ = std::thread([this] { loop(); });
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
}

JobThread::~JobThread() {
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return !busy_; });
    exiting_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void JobThread::run(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    if (busy_) throw std::logic_error("JobThread::run while a job is running");
    job_ = std::move(job);
    busy_ = true;
  }
  changed_.notify_all();
}

void JobThread::wait() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return !busy_; });
}

void JobThread::loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return busy_ || exiting_; });
    if (!busy_) return;
    auto job = std::move(job_);
    lock.unlock();
    job();
    job = nullptr;
    lock.lock();
    busy_ = false;
    changed_.notify_all();
  }
}

}  // namespace travel::net
