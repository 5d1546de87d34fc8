#pragma once
// What one episode's model calls cost, by stage, and what its grounding asked for.
// (How it is recorded: common/pipeline/episode_meter.hpp.)
#include <cstdint>
#include <map>
#include <string>

#include "common/domain/call_counts.hpp"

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

}  // namespace travel
