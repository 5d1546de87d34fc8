#pragma once
// Whether the work the calling thread does is still wanted. Whoever hands work to a thread (a
// service worker running a request) may install a check for as long as the work runs; code
// about to start a slow or paid step (a model call) asks work_abandoned() first and gives up
// when it is true: the request was given to another worker meanwhile. Without a check, work
// is always wanted. Helper threads that share a job install their parent's check
// (model::parallel_for does).
#include <functional>

namespace travel {

using StillWanted = std::function<bool()>;

class AbandonmentScope {
 public:
  explicit AbandonmentScope(const StillWanted* check) : previous_(current_) { current_ = check; }
  ~AbandonmentScope() { current_ = previous_; }
  AbandonmentScope(const AbandonmentScope&) = delete;
  AbandonmentScope& operator=(const AbandonmentScope&) = delete;

  [[nodiscard]] static const StillWanted* current() { return current_; }

 private:
  const StillWanted* previous_;
  static inline thread_local const StillWanted* current_ = nullptr;
};

[[nodiscard]] inline bool work_abandoned() {
  const StillWanted* check = AbandonmentScope::current();
  return check && *check && !(*check)();
}

}  // namespace travel
