#pragma once
// One predicted path scored against its episode: the standard VLN metrics (computed by
// common/metrics/path_metrics.hpp) and REVERIE's (common/metrics/object_goal_metrics.hpp).
namespace travel::metrics {

struct PathMetrics {
  double ne = 0, tl = 0, dtw = 0, ndtw = 0, sdtw = 0, cls = 0, spl = 0;
  bool sr = false, osr = false;
  bool exact_goal = false;  // the prediction stops at the reference's goal viewpoint itself
  // REVERIE's scoring (common/metrics/object_goal_metrics.hpp): sr, osr, spl and sdtw are then
  // by the target's visibility, and remote grounding is scored.
  bool object_goal = false;
  bool rgs = false;  // the object pointed at is the target
  double rgspl = 0;  // rgs * shortest / max(shortest, TL)
};

}  // namespace travel::metrics
