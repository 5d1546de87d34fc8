#pragma once
// What one model backend did, counted from many threads at once: HTTP requests and retries,
// token usage from the replies' `usage`, cache hits and misses, malformed replies and
// fallbacks to the embedded backend. The report reads a snapshot.
//
// Per episode: a UsageScope routes every count made on its thread (and on the threads
// parallel_for starts from there) to a UsageSink as well, under the stage the counters belong
// to ("grounding"), so the pipeline learns what one episode cost without reading global
// counters that concurrent episodes also move.
#include <atomic>
#include <iterator>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "common/domain/call_counts.hpp"

namespace travel::model {

nlohmann::json to_json(const CallCountersSnapshot& counters);

class CallCounters {
 public:
  // `stage` names these counters in a UsageSink ("landmarks", "grounding", ...).
  explicit CallCounters(std::string stage = "model") : stage_(std::move(stage)) {}

  std::atomic<int64_t> calls{0}, http_requests{0}, retries{0}, failures{0}, prompt_tokens{0},
      completion_tokens{0}, cache_hits{0}, cache_misses{0}, malformed_replies{0}, fallbacks{0}, cost_nano_usd{0};

  using Field = std::atomic<int64_t> CallCounters::*;
  // Adds n to `field` here and, under stage(), in the calling thread's UsageScope sink.
  void add(Field field, int64_t n = 1);

  const std::string& stage() const { return stage_; }
  CallCountersSnapshot snapshot() const;

 private:
  std::string stage_;
};

// Each count's live counter, in the order of kCallCountFields.
inline constexpr CallCounters::Field kCounterOfField[] = {
    &CallCounters::calls,        &CallCounters::http_requests,     &CallCounters::retries,
    &CallCounters::failures,     &CallCounters::prompt_tokens,     &CallCounters::completion_tokens,
    &CallCounters::cache_hits,   &CallCounters::cache_misses,      &CallCounters::malformed_replies,
    &CallCounters::fallbacks,    &CallCounters::cost_nano_usd,
};
static_assert(std::size(kCounterOfField) == std::size(kCallCountFields));

// The counts of one unit of work (an episode), by stage; safe to add to from many threads.
class UsageSink {
 public:
  void add(const std::string& stage, CallCounters::Field field, int64_t n);
  std::map<std::string, CallCountersSnapshot> snapshot() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<CallCounters>> stages_;
};

// While alive, every CallCounters::add on this thread also goes to `sink` (null: nowhere
// else). Scopes nest; the innermost wins and the previous one is restored. The sink must
// outlive the scope.
class UsageScope {
 public:
  explicit UsageScope(UsageSink* sink);
  ~UsageScope();
  UsageScope(const UsageScope&) = delete;
  UsageScope& operator=(const UsageScope&) = delete;

  static UsageSink* current();

 private:
  UsageSink* previous_;
};

}  // namespace travel::model
