#include "common/model_client/call_counters.hpp"

namespace travel::model {

nlohmann::json to_json(const CallCountersSnapshot& c) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& f : kCallCountFields)
    if (f.value != &CallCountersSnapshot::cost_nano_usd) out[f.name] = c.*f.value;
  out["cost_usd"] = static_cast<double>(c.cost_nano_usd) * 1e-9;
  return out;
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
  for (size_t i = 0; i < std::size(kCallCountFields); ++i)
    s.*kCallCountFields[i].value = (this->*kCounterOfField[i]).load();
  return s;
}

}  // namespace travel::model
