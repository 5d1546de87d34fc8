#include "common/method/hypothesis_table.hpp"

#include <numeric>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "common/core/error.hpp"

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
    t.metres.push_back(h.metres);
    t.actions.push_back(h.actions);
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
  out.metres = metres[h];
  out.actions = actions[h];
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
    out.push_back(travel::path_features(goal_scores[h], path_end(h) - path_begin(h), first_turn_deg[h], rise[h],
                                        metres[h], actions[h]));
  return out;
}

std::string HypothesisTable::problem() const {
  const size_t n = size();
  if (goals.size() != n || goal_scores.size() != n || first_turn_deg.size() != n || rise.size() != n ||
      metres.size() != n || actions.size() != n)
    return std::to_string(n) + " path_ends but " + std::to_string(goals.size()) + " goals, " +
           std::to_string(goal_scores.size()) + " goal_scores, " + std::to_string(first_turn_deg.size()) +
           " first_turn_deg, " + std::to_string(rise.size()) + " rise, " + std::to_string(metres.size()) +
           " metres and " + std::to_string(actions.size()) + " actions";
  if (std::string problem = paths_problem(path_nodes, path_ends, nodes.size()); !problem.empty()) return problem;
  const auto in_range = [&](int32_t i) { return i >= 0 && static_cast<size_t>(i) < nodes.size(); };
  for (size_t h = 0; h < n; ++h)
    if (!in_range(goals[h]))
      return "goals[" + std::to_string(h) + "] = " + std::to_string(goals[h]) + " is not one of the " +
             std::to_string(nodes.size()) + " nodes";
  std::unordered_set<std::string_view> seen;
  for (const auto& vp : nodes)
    if (!seen.insert(vp).second) return "node '" + vp + "' is listed twice";
  return {};
}

HypothesisPlan plan_all_hypotheses(const NavGraph& map, const ViewpointId& start, const std::vector<double>& scores,
                                   int max_hops, Routes routes) {
  if (scores.size() != static_cast<size_t>(map.size()))
    throw Error(std::to_string(scores.size()) + " node scores for the " + std::to_string(map.size()) +
                " nodes of the planning map of " + map.scan());
  HypothesisPlan plan;
  const int from = map.index_of(start);
  if (from < 0) {
    plan.problem = "start " + start + " is not on the planning map";
    return plan;
  }
  const NavGraph::RouteTree tree = route_tree(map, from, routes);
  HypothesisTable& t = plan.table;
  std::vector<int32_t> column(static_cast<size_t>(map.size()), -1);  // map index -> index into t.nodes
  std::vector<int> path;                                              // goal ... start, as map indices
  for (int v = 0; v < map.size(); ++v) {
    if (tree.hops[v] < 1 || tree.hops[v] > max_hops) continue;
    path.clear();
    for (int u = v; u >= 0; u = tree.parent[u]) path.push_back(u);
    for (auto u = path.rbegin(); u != path.rend(); ++u) {
      if (column[*u] < 0) {
        column[*u] = static_cast<int32_t>(t.nodes.size());
        t.nodes.push_back(map.id(*u));
      }
      t.path_nodes.push_back(column[*u]);
    }
    t.path_ends.push_back(static_cast<int32_t>(t.path_nodes.size()));
    t.goals.push_back(column[v]);
    t.goal_scores.push_back(scores[v]);
  }
  if (t.size() == 0) plan.problem = kNoReachableGoal;
  t.first_turn_deg.assign(t.size(), 0.0);
  t.rise.assign(t.size(), 0.0);
  t.metres.assign(t.size(), 0.0);
  t.actions.assign(t.size(), std::string());
  return plan;
}

void describe_geometry(const NavGraph& map, double heading, HypothesisTable& t) {
  std::vector<int> index;
  index.reserve(t.nodes.size());
  for (const auto& vp : t.nodes) index.push_back(map.require_index(vp));
  std::vector<int> path;
  for (size_t h = 0; h < t.size(); ++h) {
    path.clear();
    for (size_t i = t.path_begin(h); i < t.path_end(h); ++i) path.push_back(index[static_cast<size_t>(t.path_nodes[i])]);
    PathGeometry g = path_geometry(map, heading, path);
    t.first_turn_deg[h] = g.first_turn_deg;
    t.rise[h] = g.rise;
    t.metres[h] = g.metres;
    t.actions[h] = std::move(g.actions);
  }
}

std::string paths_problem(const std::vector<int32_t>& path_nodes, const std::vector<int32_t>& path_ends, size_t nodes) {
  int64_t previous = 0;
  for (size_t h = 0; h < path_ends.size(); ++h) {
    if (path_ends[h] <= previous)
      return "path_ends[" + std::to_string(h) + "] = " + std::to_string(path_ends[h]) + " leaves hypothesis " +
             std::to_string(h) + " without nodes";
    previous = path_ends[h];
  }
  if (static_cast<uint64_t>(previous) != path_nodes.size())
    return "path_ends end at " + std::to_string(previous) + " of " + std::to_string(path_nodes.size()) + " path_nodes";
  for (size_t i = 0; i < path_nodes.size(); ++i)
    if (path_nodes[i] < 0 || static_cast<size_t>(path_nodes[i]) >= nodes)
      return "path_nodes[" + std::to_string(i) + "] = " + std::to_string(path_nodes[i]) + " is not one of the " +
             std::to_string(nodes) + " nodes";
  return {};
}

}  // namespace travel
