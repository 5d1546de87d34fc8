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
  std::vector<double> goal_scores, first_turn_deg, rise;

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

}  // namespace travel
