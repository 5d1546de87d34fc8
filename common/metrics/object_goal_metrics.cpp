#include "common/metrics/object_goal_metrics.hpp"

#include <algorithm>

#include "common/core/error.hpp"

namespace travel::metrics {

PathMetrics evaluate_object_goal(const NavGraph& g, const Path& prediction, const Path& reference,
                                 const TargetVisible& visible, int target, std::optional<int> pointed) {
  if (prediction.empty() || reference.empty()) throw Error("REVERIE metrics of an empty path");
  PathMetrics m = evaluate_path(g, prediction, reference);
  m.object_goal = true;
  m.sr = visible(prediction.back());
  m.osr = std::any_of(prediction.begin(), prediction.end(), visible);
  const double shortest = g.distance(reference.front(), reference.back());
  const double ratio = std::max(shortest, m.tl) > 0 ? shortest / std::max(shortest, m.tl) : 1.0;
  m.spl = m.sr ? ratio : 0.0;
  m.sdtw = m.sr ? m.ndtw : 0.0;
  m.rgs = pointed && *pointed == target;
  m.rgspl = m.rgs ? ratio : 0.0;
  return m;
}

}  // namespace travel::metrics
