#pragma once
// Beyond the paper (method.waypoints, all_nodes): hypotheses chained through a waypoint, a node
// that looks like one of the instruction's middle landmarks. An instruction describes the way,
// not only the goal, and the way need not be the shortest route to the goal: R4R's paths are two
// R2R paths joined, and turn back on themselves. Each such hypothesis is the route from the start
// to the waypoint followed by the route from the waypoint to a goal within max_hops of it (each
// leg the shortest route under `routes`), so it can be up to 2 x max_hops steps and need not be
// the shortest route to its goal; the ranking scores it as any other path (its grounding along
// the whole path, so the landmarks are aligned in the legs' order).
#include <vector>

#include "common/method/hypothesis_table.hpp"

namespace travel {

// Appends to `table` (as plan_all_hypotheses made it, from the same start) one hypothesis per
// waypoint (in the order given; repeated ones once; the start and waypoints farther than
// max_hops from it skipped) and goal within 1..max_hops steps of the waypoint other than the
// start, in map order,
// with its score from `scores` (one per node of `map`, as node_scores gives). A path that is
// already a hypothesis of the table is not added again. Throws travel::Error naming a waypoint
// that is not on the planning map.
void add_waypoint_hypotheses(const NavGraph& map, const ViewpointId& start, const std::vector<ViewpointId>& waypoints,
                             const std::vector<double>& scores, int max_hops, Routes routes, HypothesisTable& table);

}  // namespace travel
