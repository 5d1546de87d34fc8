#pragma once
// What one episode's model calls cost, by stage, and what its grounding asked for.
//
// How it is recorded: whoever runs an episode opens an EpisodeMeter on its thread for the
// episode's length. The meter is the thread's UsageSink (call_counters.hpp): every count the
// model client, the reply cache and the model backends make on that thread, and on the
// threads parallel_for starts from it, lands there as well as in the backend's run-wide
// counters, under the stage of the backend that made it. Episodes running on other threads
// have their own meters, so nothing is shared, and neither the backend interfaces nor the
// stage functions carry an accounting argument.
#include <cstdint>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "common/model_client/call_counters.hpp"

namespace travel {

struct EpisodeUsage {
  // Only the stages that counted anything: "landmarks", "retrieval", "grounding", "rating".
  std::map<std::string, model::CallCountersSnapshot> stages;
  // Set by EpisodeResult::count_grounding where the pipeline grounds (Approach I).
  bool grounding_counted = false;
  int64_t grounding_nodes = 0;        // distinct nodes the grounder was asked about
  int64_t grounding_cells_naive = 0;  // hypotheses' path nodes x landmarks

  // All stages together.
  model::CallCountersSnapshot total() const;
  // The stage's counts (zeros if it counted nothing).
  model::CallCountersSnapshot stage(const std::string& name) const;
  // The LLM landmark extractor gave up on the model and the embedded extractor answered.
  bool landmark_fallback() const { return stage("landmarks").fallbacks > 0; }

  EpisodeUsage& operator+=(const EpisodeUsage& other);
};

// Counts what the model calls made on this thread cost while alive (see above).
class EpisodeMeter {
 public:
  EpisodeMeter() : scope_(&sink_) {}
  EpisodeMeter(const EpisodeMeter&) = delete;
  EpisodeMeter& operator=(const EpisodeMeter&) = delete;

  EpisodeUsage usage() const { return {sink_.snapshot()}; }

 private:
  model::UsageSink sink_;
  model::UsageScope scope_;
};

}  // namespace travel
