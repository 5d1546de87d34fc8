#pragma once
// REVERIE's metrics (Qi et al. 2020, tasks/REVERIE/eval_release.py of its repository): the goal
// is an object, not a place.
//   success (SR)  the target is visible from the final viewpoint;
//   oracle (OSR)  it is visible from some viewpoint of the trajectory;
//   SPL           success * shortest / max(shortest, TL), shortest the distance from the start
//                 to the reference's last viewpoint;
//   RGS           the object pointed at (predObjId) is the target, wherever the agent stopped;
//   RGSPL         RGS * the same length ratio.
// NE, nDTW, DTW, CLS and TL stay those against the reference path (path_metrics.hpp); SDTW is
// success * nDTW with this success.
//
// Worked example (tests/unit/object_goal_metrics_test.cpp): on a line a-b-c-d with unit edges,
// reference a,b,c and the target visible from c and d only: the prediction a,b,c,d succeeds with
// SPL 2/3; a,b fails (OSR 0); a,b,c,d,c succeeds with SPL 2/4, and pointing at the target
// there gives RGS 1 and RGSPL 2/4.
#include <functional>
#include <optional>

#include "common/metrics/path_metrics.hpp"

namespace travel::metrics {

// Whether the target object is visible from a viewpoint.
using TargetVisible = std::function<bool(const ViewpointId&)>;

// The path metrics of evaluate_path, then sr, osr, spl, sdtw, rgs and rgspl as above;
// `pointed` unset: no object pointed at (RGS 0).
PathMetrics evaluate_object_goal(const NavGraph& g, const Path& prediction, const Path& reference,
                                 const TargetVisible& visible, int target, std::optional<int> pointed);

}  // namespace travel::metrics
