#pragma once
// Steps 2 and 3 between the stages: the retriever's goals cut to what is planned, the
// hypotheses planned to them, and their distinct nodes.
#include <cstddef>
#include <vector>

#include "common/domain/types.hpp"
#include "common/env/nav_graph.hpp"
#include "common/method/hypotheses.hpp"
#include "common/method/hypothesis_table.hpp"
#include "common/method/method_options.hpp"

namespace travel {

// The top of the retriever's ranking a result keeps (retrieved_last): the paper's Table 1
// scores last-landmark retrieval at 10.
inline constexpr int kRetrievedLast = 10;

// The first kRetrievedLast ids of the retriever's ranking, best first; under top_k the ranking
// is then cut to the top_k goals that paths are planned to.
std::vector<ViewpointId> take_retrieved_last(std::vector<ScoredNode>& ranking, const MethodOptions& options);

// Step 3 with the configured mode, and the geometry the combined ranking reads.
HypothesisPlan plan_stage(const NavGraph& map, const ViewpointId& start, double heading,
                          const std::vector<ScoredNode>& goals, size_t landmark_count, const MethodOptions& options);
// all_nodes from every planning-map node's score in map order (node_scores), and the
// hypotheses through `waypoints` after them (common/method/waypoint_hypotheses.hpp); throws
// travel::Error under top_k or when the scores do not fit the map.
HypothesisPlan plan_stage(const NavGraph& map, const ViewpointId& start, double heading,
                          const std::vector<double>& node_scores, const MethodOptions& options,
                          const std::vector<ViewpointId>& waypoints = {});

// The note of an episode whose hypotheses were all shorter than its landmark list.
inline constexpr const char* kKeptShortNote = "every hypothesis is shorter than the landmark list; all kept";

// The distinct nodes of all hypotheses, in first-seen order: each is grounded once however
// many hypotheses share it.
std::vector<ViewpointId> distinct_nodes(const std::vector<Hypothesis>& hypotheses);

}  // namespace travel
