#pragma once
// What model calls cost, as counts: the values a run's results carry (EpisodeUsage), read off
// the model client's live counters (common/model_client/call_counters.hpp).
#include <cstdint>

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

// Every count once: its name (the proto's ModelCalls field and the JSON key; cost_nano_usd is
// written as cost_usd, in USD) and its member.
struct CallCountField {
  const char* name;
  int64_t CallCountersSnapshot::*value;
};
inline constexpr CallCountField kCallCountFields[] = {
    {"calls", &CallCountersSnapshot::calls},
    {"http_requests", &CallCountersSnapshot::http_requests},
    {"retries", &CallCountersSnapshot::retries},
    {"failures", &CallCountersSnapshot::failures},
    {"prompt_tokens", &CallCountersSnapshot::prompt_tokens},
    {"completion_tokens", &CallCountersSnapshot::completion_tokens},
    {"cache_hits", &CallCountersSnapshot::cache_hits},
    {"cache_misses", &CallCountersSnapshot::cache_misses},
    {"malformed_replies", &CallCountersSnapshot::malformed_replies},
    {"fallbacks", &CallCountersSnapshot::fallbacks},
    {"cost_nano_usd", &CallCountersSnapshot::cost_nano_usd},
};

inline CallCountersSnapshot& CallCountersSnapshot::operator+=(const CallCountersSnapshot& o) {
  for (const auto& f : kCallCountFields) this->*f.value += o.*f.value;
  return *this;
}

inline bool CallCountersSnapshot::empty() const {
  for (const auto& f : kCallCountFields)
    if (this->*f.value != 0) return false;
  return true;
}

}  // namespace travel::model
