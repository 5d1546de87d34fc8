#include "common/model_client/call_counters.hpp"

namespace travel::model {

CallCountersSnapshot& CallCountersSnapshot::operator+=(const CallCountersSnapshot& o) {
  calls += o.calls;
  http_requests += o.http_requests;
  retries += o.retries;
  failures += o.failures;
  prompt_tokens += o.prompt_tokens;
  completion_tokens += o.completion_tokens;
  cache_hits += o.cache_hits;
  cache_misses += o.cache_misses;
  malformed_replies += o.malformed_replies;
  fallbacks += o.fallbacks;
  cost_nano_usd += o.cost_nano_usd;
  return *this;
}

bool CallCountersSnapshot::empty() const {
  return calls == 0 && http_requests == 0 && retries == 0 && failures == 0 && prompt_tokens == 0 &&
         completion_tokens == 0 && cache_hits == 0 && cache_misses == 0 && malformed_replies == 0 && fallbacks == 0 &&
         cost_nano_usd == 0;
}

nlohmann::json to_json(const CallCountersSnapshot& c) {
  return {{"calls", c.calls},
          {"http_requests", c.http_requests},
          {"retries", c.retries},
          {"failures", c.failures},
          {"prompt_tokens", c.prompt_tokens},
          {"completion_tokens", c.completion_tokens},
          {"cache_hits", c.cache_hits},
          {"cache_misses", c.cache_misses},
          {"malformed_replies", c.malformed_replies},
          {"fallbacks", c.fallbacks},
          {"cost_usd", static_cast<double>(c.cost_nano_usd) * 1e-9}};
}

namespace {
thread_local UsageSink* current_sink = nullptr;
}  // namespace

void CallCounters::add(Field field, int64_t n) {
  (this->*field) += n;
  if (current_sink) current_sink->add(stage_, field, n);
}

void UsageSink::add(const std::string& stage, CallCounters::Field field, int64_t n) {
  std::lock_guard lock(mutex_);
  auto& counters = stages_[stage];
  if (!counters) counters = std::make_unique<CallCounters>(stage);
  ((*counters).*field) += n;
}

std::map<std::string, CallCountersSnapshot> UsageSink::snapshot() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, CallCountersSnapshot> out;
  for (const auto& [stage, counters] : stages_) out[stage] = counters->snapshot();
  return out;
}

UsageScope::UsageScope(UsageSink* sink) : previous_(current_sink) { current_sink = sink; }
UsageScope::~UsageScope() { current_sink = previous_; }
UsageSink* UsageScope::current() { return current_sink; }

CallCountersSnapshot CallCounters::snapshot() const {
  CallCountersSnapshot s;
  s.calls = calls.load();
  s.http_requests = http_requests.load();
  s.retries = retries.load();
  s.failures = failures.load();
  s.prompt_tokens = prompt_tokens.load();
  s.completion_tokens = completion_tokens.load();
  s.cache_hits = cache_hits.load();
  s.cache_misses = cache_misses.load();
  s.malformed_replies = malformed_replies.load();
  s.fallbacks = fallbacks.load();
  s.cost_nano_usd = cost_nano_usd.load();
  return s;
}

}  // namespace travel::model
