#pragma once
// One long-lived thread that runs a worker's jobs one at a time: the worker's loop keeps
// answering heartbeats while a handler works, and no thread is started per request.
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace travel::net {

class JobThread {
 public:
  JobThread();
  // Waits for the job in hand, if any, then ends the thread.
  ~JobThread();
  JobThread(const JobThread&) = delete;
  JobThread& operator=(const JobThread&) = delete;

  // Hands `job` to the thread; the previous one must have returned (wait()).
  void run(std::function<void()> job);
  // Until the job handed last has returned.
  void wait();

 private:
  void loop();

  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<void()> job_;
  bool busy_ = false;
  bool exiting_ = false;
  std::thread thread_;
};

}  // namespace travel::net
