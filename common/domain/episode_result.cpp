#include "common/domain/episode_result.hpp"

#include <set>

namespace travel {

Path EpisodeResult::chosen_path(size_t repeat) const {
  if (repeat < chosen.size() && chosen[repeat] >= 0) return hypotheses.at(chosen[repeat]).path;
  return {episode.reference.front()};
}

namespace {

int64_t naive_cells(const std::vector<Hypothesis>& hypotheses, size_t landmarks) {
  int64_t cells = 0;
  for (const auto& h : hypotheses) cells += static_cast<int64_t>(h.path.size() * landmarks);
  return cells;
}

}  // namespace

void EpisodeResult::count_grounding(size_t grounded_nodes, size_t path_nodes) {
  usage.grounding_counted = true;
  if (landmarks.empty()) return;
  usage.grounding_nodes += static_cast<int64_t>(grounded_nodes);
  usage.grounding_cells_naive += static_cast<int64_t>(path_nodes * landmarks.size());
}

int64_t EpisodeResult::grounding_cells_naive() const {
  if (usage.grounding_counted) return usage.grounding_cells_naive;
  return grounding.empty() ? 0 : naive_cells(hypotheses, landmarks.size());
}

int64_t EpisodeResult::grounding_nodes() const {
  if (usage.grounding_counted) return usage.grounding_nodes;
  if (grounding.empty() || landmarks.empty()) return 0;
  std::set<ViewpointId> nodes;
  for (const auto& h : hypotheses) nodes.insert(h.path.begin(), h.path.end());
  return static_cast<int64_t>(nodes.size());
}

int64_t EpisodeResult::grounding_calls() const {
  const model::CallCountersSnapshot counts = usage.stage("grounding");
  return counts.asked_a_model() ? counts.calls : grounding_nodes();
}

}  // namespace travel
