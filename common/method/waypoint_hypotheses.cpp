#include "common/method/waypoint_hypotheses.hpp"

#include <set>

#include "common/core/error.hpp"

namespace travel {

namespace {

// Map index -> index into table.nodes (-1: not a column yet).
std::vector<int32_t> columns_of(const NavGraph& map, const HypothesisTable& table) {
  std::vector<int32_t> column(static_cast<size_t>(map.size()), -1);
  for (size_t c = 0; c < table.nodes.size(); ++c) column[static_cast<size_t>(map.require_index(table.nodes[c]))] =
      static_cast<int32_t>(c);
  return column;
}

// The route from the tree's start to `v` as map indices, start first (empty if unreachable).
std::vector<int> route(const NavGraph::RouteTree& tree, int v) {
  std::vector<int> out;
  if (tree.hops[static_cast<size_t>(v)] < 0) return out;
  for (int u = v; u >= 0; u = tree.parent[static_cast<size_t>(u)]) out.push_back(u);
  return {out.rbegin(), out.rend()};
}

}  // namespace

void add_waypoint_hypotheses(const NavGraph& map, const ViewpointId& start, const std::vector<ViewpointId>& waypoints,
                             const std::vector<double>& scores, int max_hops, Routes routes, HypothesisTable& t) {
  if (waypoints.empty()) return;
  if (scores.size() != static_cast<size_t>(map.size()))
    throw Error(std::to_string(scores.size()) + " node scores for the " + std::to_string(map.size()) +
                " nodes of the planning map of " + map.scan());
  const int from = map.index_of(start);
  if (from < 0) return;  // plan_all_hypotheses has said so
  std::vector<int32_t> column = columns_of(map, t);
  const auto column_of = [&](int v) {
    auto& c = column[static_cast<size_t>(v)];
    if (c < 0) {
      c = static_cast<int32_t>(t.nodes.size());
      t.nodes.push_back(map.id(v));
    }
    return c;
  };
  // Every path already in the table, as columns, so none is added twice.
  std::set<std::vector<int32_t>> known;
  for (size_t h = 0; h < t.size(); ++h)
    known.emplace(t.path_nodes.begin() + static_cast<std::ptrdiff_t>(t.path_begin(h)),
                  t.path_nodes.begin() + static_cast<std::ptrdiff_t>(t.path_end(h)));
  const NavGraph::RouteTree from_start = route_tree(map, from, routes);
  std::vector<char> used(static_cast<size_t>(map.size()), 0);
  std::vector<int32_t> path;
  for (const ViewpointId& id : waypoints) {
    const int w = map.index_of(id);
    if (w < 0) throw Error("waypoint " + id + " is not on the planning map of " + map.scan());
    const int first_hops = from_start.hops[static_cast<size_t>(w)];
    if (used[static_cast<size_t>(w)] || first_hops < 1 || first_hops > max_hops) continue;
    used[static_cast<size_t>(w)] = 1;
    std::vector<int32_t> first_leg;
    for (int u : route(from_start, w)) first_leg.push_back(column_of(u));
    const NavGraph::RouteTree from_waypoint = route_tree(map, w, routes);
    for (int g = 0; g < map.size(); ++g) {
      const int hops = from_waypoint.hops[static_cast<size_t>(g)];
      if (hops < 1 || hops > max_hops || g == from) continue;
      path = first_leg;
      const std::vector<int> second_leg = route(from_waypoint, g);
      for (size_t k = 1; k < second_leg.size(); ++k) path.push_back(column_of(second_leg[k]));
      if (!known.insert(path).second) continue;
      t.path_nodes.insert(t.path_nodes.end(), path.begin(), path.end());
      t.path_ends.push_back(static_cast<int32_t>(t.path_nodes.size()));
      t.goals.push_back(column_of(g));
      t.goal_scores.push_back(scores[static_cast<size_t>(g)]);
      t.first_turn_deg.push_back(0.0);
      t.rise.push_back(0.0);
      t.metres.push_back(0.0);
      t.actions.emplace_back();
    }
  }
}

}  // namespace travel
