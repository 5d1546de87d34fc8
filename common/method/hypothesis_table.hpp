#pragma once
// An episode's hypotheses as columns: each distinct node once, paths as indices into them.
// What the paths service sends and the coordinator holds while an episode is grounded and
// ranked: an all_nodes episode has a hypothesis per node within max_hops, whose shortest paths
// share most of their nodes, so this is a few arrays instead of an id string per path node,
// and only the written hypotheses are ever turned back into Hypothesis values.
#include <cstdint>
#include <string>
#include <vector>

#include "common/method/hypotheses.hpp"

namespace travel {

struct HypothesisTable {
  std::vector<ViewpointId> nodes;   // distinct, in the order the paths first visit them
  std::vector<int32_t> path_nodes;  // every path's nodes, one path after another, into `nodes`
  std::vector<int32_t> path_ends;   // hypothesis h's path is path_nodes[path_ends[h - 1], path_ends[h])
  std::vector<int32_t> goals;       // into `nodes`
  std::vector<double> goal_scores, first_turn_deg, rise, metres;
  std::vector<std::string> actions;

  static HypothesisTable of(const std::vector<Hypothesis>& hypotheses);
  size_t size() const { return path_ends.size(); }
  size_t path_begin(size_t h) const { return h == 0 ? 0 : static_cast<size_t>(path_ends[h - 1]); }
  size_t path_end(size_t h) const { return static_cast<size_t>(path_ends[h]); }
  Hypothesis hypothesis(size_t h) const;
  // Hypotheses `indices`, in that order; without an argument, all of them.
  std::vector<Hypothesis> hypotheses(const std::vector<size_t>& indices) const;
  std::vector<Hypothesis> hypotheses() const;
  std::vector<PathFeatures> path_features() const;
  // Why the table is not one (columns of different lengths, paths that do not end in order or
  // are empty, an index out of range, a node listed twice); empty when it is.
  std::string problem() const;
};

// Planned hypotheses: a table, or why there is none (the start is not on the planning map, or
// no goal is reachable from it); kept_short as in HypothesisSet.
struct HypothesisPlan {
  HypothesisTable table;
  std::string problem;
  bool kept_short = false;
};

// Beyond the paper (method.hypotheses: all_nodes): every node within 1..max_hops steps of the
// start (along its route under `routes`) is a goal, in map order, with its score from
// `scores` (one per node of `map` in map order, as node_scores gives), so no good goal is lost to
// a poor top-k. Short paths are kept: the length prior, not the landmark count, judges length
// there. One tree of shortest routes serves every goal, and the table is written straight from
// it (no id string per path node): it equals HypothesisTable::of the hypotheses those routes
// make. Throws travel::Error when there is not one score per node.
HypothesisPlan plan_all_hypotheses(const NavGraph& map, const ViewpointId& start, const std::vector<double>& scores,
                                   int max_hops, Routes routes);
// Fills the geometry columns (path_geometry of each hypothesis), each distinct node looked up once.
void describe_geometry(const NavGraph& map, double heading, HypothesisTable& table);

// Why path_nodes and path_ends, as a table has them, are not paths over `nodes` node columns:
// a path that is empty or out of order, an index out of range; empty when they are.
std::string paths_problem(const std::vector<int32_t>& path_nodes, const std::vector<int32_t>& path_ends, size_t nodes);

}  // namespace travel
