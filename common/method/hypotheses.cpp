#include "common/method/hypotheses.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/core/error.hpp"
#include "common/method/actions.hpp"

namespace travel {

namespace {

HypothesisSet keep_long_enough(std::vector<Hypothesis> reachable, size_t landmark_count) {
  HypothesisSet result;
  if (reachable.empty()) {
    result.problem = kNoReachableGoal;
    return result;
  }
  const auto long_enough = [&](const Hypothesis& h) { return h.path.size() >= landmark_count; };
  if (std::none_of(reachable.begin(), reachable.end(), long_enough)) {
    result.hypotheses = std::move(reachable);
    result.kept_short = true;
    return result;
  }
  for (Hypothesis& h : reachable)
    if (long_enough(h)) result.hypotheses.push_back(std::move(h));
  return result;
}

}  // namespace

Routes parse_routes(const std::string& text) {
  if (text == "metres") return Routes::kMetres;
  if (text == "steps") return Routes::kSteps;
  throw Error("routes '" + text + "' is not known (metres | steps)");
}

std::string to_string(Routes routes) { return routes == Routes::kSteps ? "steps" : "metres"; }

NavGraph::RouteTree route_tree(const NavGraph& map, int start, Routes routes) {
  return routes == Routes::kSteps ? map.bfs(start) : map.shortest_routes(start);
}

HypothesisSet plan_hypotheses(const NavGraph& map, const ViewpointId& start, const std::vector<ScoredNode>& goals,
                              size_t landmark_count, Routes routes) {
  const int from = map.index_of(start);
  if (from < 0) return {{}, "start " + start + " is not on the planning map", false};
  const NavGraph::RouteTree tree = route_tree(map, from, routes);
  std::vector<Hypothesis> reachable;
  for (const ScoredNode& goal : goals) {
    Path path = map.path_to(tree, map.index_of(goal.id));
    if (!path.empty()) reachable.push_back({goal.id, goal.score, std::move(path)});
  }
  return keep_long_enough(std::move(reachable), landmark_count);
}

std::vector<double> node_scores(const NavGraph& map, const std::vector<ScoredNode>& goals) {
  std::vector<double> scores(static_cast<size_t>(map.size()), 0.0);
  std::vector<char> seen(scores.size(), 0);
  for (const ScoredNode& g : goals)
    if (const int v = map.index_of(g.id); v >= 0 && !seen[v]) seen[v] = 1, scores[v] = g.score;
  return scores;
}

PathGeometry path_geometry(const NavGraph& map, double heading, const std::vector<int>& path) {
  PathGeometry g;
  if (path.empty()) return g;
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(path.size());
  for (int i : path) positions.push_back(map.position(i));
  const Eigen::Vector3d& start = positions.front();
  g.rise = positions.back().z() - start.z();
  for (size_t k = 1; k < positions.size(); ++k) g.metres += (positions[k] - positions[k - 1]).norm();
  if (positions.size() < 2) return g;
  const Eigen::Vector3d step = positions[1] - start;
  double turn = std::atan2(step.x(), step.y()) - heading;
  if (!std::isfinite(turn)) throw Error("start heading " + std::to_string(heading) + " is not a finite angle");
  // A heading of many turns (from a request or a file) would take the loops below billions of steps.
  if (std::abs(turn) > 4 * std::numbers::pi) turn = std::remainder(turn, 2 * std::numbers::pi);
  while (turn > std::numbers::pi) turn -= 2 * std::numbers::pi;
  while (turn <= -std::numbers::pi) turn += 2 * std::numbers::pi;
  g.first_turn_deg = turn * 180.0 / std::numbers::pi;
  g.actions = path_actions(positions, heading);
  return g;
}

PathFeatures path_features(double goal_score, size_t path_nodes, double first_turn_deg, double rise, double metres,
                           std::string actions) {
  return {goal_score, static_cast<int>(path_nodes) - 1, first_turn_deg, rise, metres, std::move(actions)};
}

PathFeatures path_features(const Hypothesis& h) {
  return path_features(h.goal_score, h.path.size(), h.first_turn_deg, h.rise, h.metres, h.actions);
}

std::vector<PathFeatures> path_features(const std::vector<Hypothesis>& hypotheses) {
  std::vector<PathFeatures> out;
  out.reserve(hypotheses.size());
  for (const auto& h : hypotheses) out.push_back(path_features(h));
  return out;
}

}  // namespace travel
