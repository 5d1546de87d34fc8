#include "common/pipeline/planning.hpp"

#include <unordered_set>

#include "common/core/error.hpp"
#include "common/method/waypoint_hypotheses.hpp"

namespace travel {

std::vector<ViewpointId> distinct_nodes(const std::vector<Hypothesis>& hypotheses) {
  std::vector<ViewpointId> nodes;
  std::unordered_set<ViewpointId> seen;
  for (const auto& h : hypotheses)
    for (const auto& vp : h.path)
      if (seen.insert(vp).second) nodes.push_back(vp);
  return nodes;
}

std::vector<ViewpointId> take_retrieved_last(std::vector<ScoredNode>& ranking, const MethodOptions& options) {
  std::vector<ViewpointId> top;
  for (size_t i = 0; i < ranking.size() && i < static_cast<size_t>(kRetrievedLast); ++i) top.push_back(ranking[i].id);
  if (options.hypotheses == HypothesisMode::kTopK && ranking.size() > static_cast<size_t>(options.top_k))
    ranking.resize(static_cast<size_t>(options.top_k));
  return top;
}

HypothesisPlan plan_stage(const NavGraph& map, const ViewpointId& start, double heading,
                          const std::vector<ScoredNode>& goals, size_t landmark_count, const MethodOptions& options) {
  if (options.hypotheses == HypothesisMode::kAllNodes)
    return plan_stage(map, start, heading, node_scores(map, goals), options);
  HypothesisSet set = plan_hypotheses(map, start, goals, landmark_count, options.routes);
  HypothesisPlan plan{HypothesisTable::of(set.hypotheses), std::move(set.problem), set.kept_short};
  describe_geometry(map, heading, plan.table);
  return plan;
}

HypothesisPlan plan_stage(const NavGraph& map, const ViewpointId& start, double heading,
                          const std::vector<double>& node_scores, const MethodOptions& options,
                          const std::vector<ViewpointId>& waypoints) {
  if (options.hypotheses != HypothesisMode::kAllNodes)
    throw Error("node scores plan every node's hypothesis (hypotheses: all_nodes), not top_k");
  HypothesisPlan plan = plan_all_hypotheses(map, start, node_scores, options.max_hops, options.routes);
  add_waypoint_hypotheses(map, start, waypoints, node_scores, options.max_hops, options.routes, plan.table);
  describe_geometry(map, heading, plan.table);
  return plan;
}

}  // namespace travel
