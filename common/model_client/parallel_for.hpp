#pragma once
// Runs body(i) for i in [0, n) on up to `threads` threads (the caller's included) and
// rethrows the first exception once all have stopped; the rest of the work is skipped after
// a failure. The helpers count model usage where the caller does (UsageScope) and share its
// abandonment check (AbandonmentScope).
#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "common/core/abandonment.hpp"
#include "common/model_client/call_counters.hpp"

namespace travel::model {

inline void parallel_for(size_t n, int threads, const std::function<void(size_t)>& body) {
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first;
  std::mutex mutex;
  UsageSink* const sink = UsageScope::current();
  const StillWanted* const wanted = AbandonmentScope::current();
  const auto work = [&] {
    UsageScope scope(sink);
    AbandonmentScope abandonment(wanted);
    for (size_t i; !failed && (i = next++) < n;) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!first) first = std::current_exception();
        failed = true;
      }
    }
  };
  const size_t helpers = std::min<size_t>(n, std::max(1, threads)) - (n > 0 ? 1 : 0);
  std::vector<std::thread> pool;
  for (size_t t = 0; t < helpers; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (first) std::rethrow_exception(first);
}

}  // namespace travel::model
