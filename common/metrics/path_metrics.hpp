#pragma once
// The standard VLN path metrics. All distances are geodesic (shortest path over Euclidean edge
// lengths) on the full navigation graph, whatever map the agent planned on.
//
// Worked example (Ilharco et al. 2019, also tests/unit/path_metrics_test.cpp): on a 4 x 3 grid
// with unit edges, prediction (0,0),(1,0),(2,0),(3,0) against reference (0,0),(1,0),(2,1),(3,2):
//   DTW = 0 + 0 + 1 + 2 = 3, nDTW = exp(-3 / (3 * 4)) = 0.7788,
//   NE = d((3,0),(3,2)) = 2 < 3 so success, SDTW = 0.7788;
//   the prediction's first two nodes end 4 from the goal: SDTW = 0.
#include "common/domain/path_metrics.hpp"
#include "common/domain/types.hpp"
#include "common/env/nav_graph.hpp"

namespace travel::metrics {

inline constexpr double kSuccessDistance = 3.0;  // metres, R2R's success radius and DTW threshold

// Dynamic time warping: the least total distance of a monotone alignment of the two paths.
double dtw(const NavGraph& g, const Path& prediction, const Path& reference);
// exp(-DTW / (|reference| * threshold)).
double ndtw(const NavGraph& g, const Path& prediction, const Path& reference, double threshold = kSuccessDistance);
// Coverage weighted by length score (Jain et al. 2019).
double cls(const NavGraph& g, const Path& prediction, const Path& reference, double threshold = kSuccessDistance);
// Trajectory length: the sum of geodesic distances between consecutive nodes.
double path_length(const NavGraph& g, const Path& path);
// Navigation error: distance from the prediction's last node to the reference's.
double navigation_error(const NavGraph& g, const Path& prediction, const Path& reference);
// Oracle success: some node of the prediction is within the threshold of the goal.
bool oracle_success(const NavGraph& g, const Path& prediction, const Path& reference,
                    double threshold = kSuccessDistance);

// Every metric above for one prediction, and SDTW = success * nDTW; SPL = success * shortest /
// max(shortest, TL) where shortest is the geodesic distance from the reference's start to its goal.
PathMetrics evaluate_path(const NavGraph& g, const Path& prediction, const Path& reference,
                          double threshold = kSuccessDistance);

}  // namespace travel::metrics
