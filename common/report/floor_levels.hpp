#pragma once
// The floors of a scan, found from the viewpoints' heights: the connectivity data carries no
// level, so heights that chain within 0.3 m form a group, groups holding enough viewpoints are
// floors, and every viewpoint (stairs included) belongs to the floor nearest its height.
#include <vector>

#include "common/env/nav_graph.hpp"

namespace travel::report {

struct FloorLevels {
  std::vector<double> heights;  // each floor's mean camera height (m), ascending
  std::vector<int> floor_of;    // per graph node: index into heights
};

FloorLevels find_floor_levels(const NavGraph& graph);

}  // namespace travel::report
