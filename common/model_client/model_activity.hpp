#pragma once
// A process-wide count that grows while model calls get anywhere: a request sent, an answer or
// error back, bytes moving (or libcurl's once-a-second progress tick while it waits on a slow
// server), a retry's backoff waited out. A worker's heartbeats carry it so that the broker can
// tell a handler waiting on its model from one that is stuck.
#include <atomic>
#include <cstdint>

namespace travel::model {

inline std::atomic<std::uint64_t>& model_activity_counter() {
  static std::atomic<std::uint64_t> count{0};
  return count;
}

inline void note_model_activity() { model_activity_counter().fetch_add(1, std::memory_order_relaxed); }

inline std::uint64_t model_activity() { return model_activity_counter().load(std::memory_order_relaxed); }

}  // namespace travel::model
