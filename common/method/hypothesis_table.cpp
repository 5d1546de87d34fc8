#include "common/method/hypothesis_table.hpp"

#include <numeric>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

namespace travel {

HypothesisTable HypothesisTable::of(const std::vector<Hypothesis>& hypotheses) {
  HypothesisTable t;
  std::unordered_map<std::string_view, int32_t> index;  // views `hypotheses`' strings
  const auto node = [&](const ViewpointId& vp) {
    const auto [it, added] = index.emplace(vp, static_cast<int32_t>(t.nodes.size()));
    if (added) t.nodes.push_back(vp);
    return it->second;
  };
  for (const auto& h : hypotheses) {
    for (const auto& vp : h.path) t.path_nodes.push_back(node(vp));
    t.path_ends.push_back(static_cast<int32_t>(t.path_nodes.size()));
    t.goals.push_back(node(h.goal));
    t.goal_scores.push_back(h.goal_score);
    t.first_turn_deg.push_back(h.first_turn_deg);
    t.rise.push_back(h.rise);
  }
  return t;
}

Hypothesis HypothesisTable::hypothesis(size_t h) const {
  Hypothesis out;
  out.goal = nodes[static_cast<size_t>(goals[h])];
  out.goal_score = goal_scores[h];
  out.path.reserve(path_end(h) - path_begin(h));
  for (size_t i = path_begin(h); i < path_end(h); ++i) out.path.push_back(nodes[static_cast<size_t>(path_nodes[i])]);
  out.first_turn_deg = first_turn_deg[h];
  out.rise = rise[h];
  return out;
}

std::vector<Hypothesis> HypothesisTable::hypotheses(const std::vector<size_t>& indices) const {
  std::vector<Hypothesis> out;
  out.reserve(indices.size());
  for (size_t h : indices) out.push_back(hypothesis(h));
  return out;
}

std::vector<Hypothesis> HypothesisTable::hypotheses() const {
  std::vector<size_t> all(size());
  std::iota(all.begin(), all.end(), 0);
  return hypotheses(all);
}

std::vector<PathFeatures> HypothesisTable::path_features() const {
  std::vector<PathFeatures> out;
  out.reserve(size());
  for (size_t h = 0; h < size(); ++h)
    out.push_back({goal_scores[h], static_cast<int>(path_end(h) - path_begin(h)) - 1, first_turn_deg[h], rise[h]});
  return out;
}

std::string HypothesisTable::problem() const {
  const size_t n = size();
  if (goals.size() != n || goal_scores.size() != n || first_turn_deg.size() != n || rise.size() != n)
    return std::to_string(n) + " path_ends but " + std::to_string(goals.size()) + " goals, " +
           std::to_string(goal_scores.size()) + " goal_scores, " + std::to_string(first_turn_deg.size()) +
           " first_turn_deg and " + std::to_string(rise.size()) + " rise";
  int64_t previous = 0;
  for (size_t h = 0; h < n; ++h) {
    if (path_ends[h] <= previous)
      return "path_ends[" + std::to_string(h) + "] = " + std::to_string(path_ends[h]) +
             " leaves hypothesis " + std::to_string(h) + " without nodes";
    previous = path_ends[h];
  }
  if (static_cast<uint64_t>(previous) != path_nodes.size())
    return "path_ends end at " + std::to_string(previous) + " of " + std::to_string(path_nodes.size()) + " path_nodes";
  const auto in_range = [&](int32_t i) { return i >= 0 && static_cast<size_t>(i) < nodes.size(); };
  for (size_t i = 0; i < path_nodes.size(); ++i)
    if (!in_range(path_nodes[i]))
      return "path_nodes[" + std::to_string(i) + "] = " + std::to_string(path_nodes[i]) + " is not one of the " +
             std::to_string(nodes.size()) + " nodes";
  for (size_t h = 0; h < n; ++h)
    if (!in_range(goals[h]))
      return "goals[" + std::to_string(h) + "] = " + std::to_string(goals[h]) + " is not one of the " +
             std::to_string(nodes.size()) + " nodes";
  std::unordered_set<std::string_view> seen;
  for (const auto& vp : nodes)
    if (!seen.insert(vp).second) return "node '" + vp + "' is listed twice";
  return {};
}

}  // namespace travel
