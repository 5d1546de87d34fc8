#pragma once
// Step 3: one path hypothesis per retrieved goal, the shortest path on the planning map from the
// start to the goal, shortest in metres or in steps (Routes); deterministic either way.
#include <string>
#include <vector>

#include "common/env/nav_graph.hpp"
#include "common/domain/hypothesis.hpp"

namespace travel {

// What "shortest" means for a hypothesis's path: the route shortest in metres, the one R2R's
// reference paths take (every one of R2R train's), or the paper's BFS path of fewest steps
// (edges weight 1; of equally few, the one through nodes first in the map's order).
enum class Routes { kMetres, kSteps };
Routes parse_routes(const std::string& text);  // "metres" | "steps"
std::string to_string(Routes routes);
// The tree of every node's route from `start` under `routes`.
NavGraph::RouteTree route_tree(const NavGraph& map, int start, Routes routes);

// What the ranking reads of a hypothesis besides its grounding: the goal's retrieval score,
// the path's length and geometry (the path's nodes are the grounding matrix's columns).
struct PathFeatures {
  double goal_score = 0.0;
  int hops = 0;  // path nodes - 1
  double first_turn_deg = 0.0;
  double rise = 0.0;
  double metres = 0.0;
  std::string actions;
};
// Of a path of `path_nodes` nodes, however its hypothesis is held.
PathFeatures path_features(double goal_score, size_t path_nodes, double first_turn_deg, double rise, double metres,
                           std::string actions);
PathFeatures path_features(const Hypothesis& hypothesis);
std::vector<PathFeatures> path_features(const std::vector<Hypothesis>& hypotheses);

// The problem of a plan whose start reaches no goal, in either mode.
inline constexpr const char* kNoReachableGoal = "no retrieved goal is reachable from the start";

struct HypothesisSet {
  std::vector<Hypothesis> hypotheses;
  // Set when the start is not on the planning map or no goal is reachable from it.
  std::string problem;
  // Set when every reachable hypothesis had fewer nodes than landmarks and all were kept.
  bool kept_short = false;
};

// Goals the start cannot reach are skipped; hypotheses with fewer nodes than `landmark_count`
// are dropped, unless that would drop them all (then all are kept and `kept_short` is set:
// choosing among short paths beats standing still).
HypothesisSet plan_hypotheses(const NavGraph& map, const ViewpointId& start, const std::vector<ScoredNode>& goals,
                              size_t landmark_count, Routes routes);

// Every node's score in map order: its first entry in `goals`, 0 where it has none.
std::vector<double> node_scores(const NavGraph& map, const std::vector<ScoredNode>& goals);

// What a hypothesis's first_turn_deg, rise, metres and actions hold, of a path given by map
// indices, start first. `heading` is the simulator's: radians, 0 facing +y, clockwise.
struct PathGeometry {
  double first_turn_deg = 0.0;
  double rise = 0.0;
  double metres = 0.0;
  std::string actions;
};
PathGeometry path_geometry(const NavGraph& map, double heading, const std::vector<int>& path);

}  // namespace travel
