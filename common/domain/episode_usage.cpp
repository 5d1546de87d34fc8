#include "common/domain/episode_usage.hpp"

namespace travel {

model::CallCountersSnapshot EpisodeUsage::total() const {
  model::CallCountersSnapshot sum;
  for (const auto& [name, counts] : stages) sum += counts;
  return sum;
}

model::CallCountersSnapshot EpisodeUsage::stage(const std::string& name) const {
  const auto it = stages.find(name);
  return it == stages.end() ? model::CallCountersSnapshot{} : it->second;
}

EpisodeUsage& EpisodeUsage::operator+=(const EpisodeUsage& other) {
  for (const auto& [name, counts] : other.stages) stages[name] += counts;
  grounding_counted = grounding_counted || other.grounding_counted;
  grounding_nodes += other.grounding_nodes;
  grounding_cells_naive += other.grounding_cells_naive;
  return *this;
}

}  // namespace travel
