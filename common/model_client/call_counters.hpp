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
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

namespace travel::model {

struct CallCountersSnapshot {
  int64_t calls = 0;             // answers obtained from the server (not the cache)
  int64_t http_requests = 0;     // attempts sent, retries included
  int64_t retries = 0;
  int64_t failures = 0;          // calls that gave up
  int64_t prompt_tokens = 0;
  int64_t completion_tokens = 0;
  int64_t cache_hits = 0;
  int64_t cache_misses = 0;
  int64_t malformed_replies = 0; // replies the backend could not parse
  int64_t fallbacks = 0;         // answers the embedded backend gave instead
  int64_t cost_nano_usd = 0;     // the tokens at the backend's `pricing`, in 1e-9 USD

  CallCountersSnapshot& operator+=(const CallCountersSnapshot& other);
  // Whether a model was asked at all (a cache answer counts): every ask records a cache hit,
  // a cache miss or an HTTP request.
  bool asked_a_model() const { return cache_hits + cache_misses + http_requests + failures > 0; }
  bool empty() const;
};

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

// The counts of one unit of work (an episode), by stage; safe to add to from many threads.
// Every counter once: its name (the proto's ModelCalls field and the JSON key; cost_nano_usd is
// written as cost_usd, in USD) and where it lives in each struct.
struct CallCounterField {
  const char* name;
  int64_t CallCountersSnapshot::*value;
  CallCounters::Field counter;
};
inline constexpr CallCounterField kCallCounterFields[] = {
    {"calls", &CallCountersSnapshot::calls, &CallCounters::calls},
    {"http_requests", &CallCountersSnapshot::http_requests, &CallCounters::http_requests},
    {"retries", &CallCountersSnapshot::retries, &CallCounters::retries},
    {"failures", &CallCountersSnapshot::failures, &CallCounters::failures},
    {"prompt_tokens", &CallCountersSnapshot::prompt_tokens, &CallCounters::prompt_tokens},
    {"completion_tokens", &CallCountersSnapshot::completion_tokens, &CallCounters::completion_tokens},
    {"cache_hits", &CallCountersSnapshot::cache_hits, &CallCounters::cache_hits},
    {"cache_misses", &CallCountersSnapshot::cache_misses, &CallCounters::cache_misses},
    {"malformed_replies", &CallCountersSnapshot::malformed_replies, &CallCounters::malformed_replies},
    {"fallbacks", &CallCountersSnapshot::fallbacks, &CallCounters::fallbacks},
    {"cost_nano_usd", &CallCountersSnapshot::cost_nano_usd, &CallCounters::cost_nano_usd},
};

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
