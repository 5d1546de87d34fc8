#include "common/report/floor_levels.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace travel::report {

namespace {

constexpr double kChainGap = 0.3;  // m: heights closer than this belong to one group

struct Group {
  double sum = 0;
  int count = 0;
  double mean() const { return sum / count; }
};

}  // namespace

FloorLevels find_floor_levels(const NavGraph& graph) {
  FloorLevels levels;
  const int n = graph.size();
  if (n == 0) return levels;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return graph.position(a).z() < graph.position(b).z(); });
  std::vector<Group> groups;
  double previous = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    const double z = graph.position(order[k]).z();
    if (k == 0 || z - previous > kChainGap) groups.emplace_back();
    groups.back().sum += z;
    ++groups.back().count;
    previous = z;
  }
  // A floor holds at least 2 viewpoints and 5% of them; stairs' lone steps do not.
  const int min_count = std::max(2, static_cast<int>(std::ceil(0.05 * n)));
  for (const auto& g : groups)
    if (g.count >= min_count) levels.heights.push_back(g.mean());
  if (levels.heights.empty()) {
    const auto largest = std::max_element(groups.begin(), groups.end(),
                                          [](const Group& a, const Group& b) { return a.count < b.count; });
    levels.heights.push_back(largest->mean());
  }
  levels.floor_of.resize(n);
  for (int i = 0; i < n; ++i) {
    const double z = graph.position(i).z();
    int best = 0;
    for (int f = 1; f < static_cast<int>(levels.heights.size()); ++f)
      if (std::abs(levels.heights[f] - z) < std::abs(levels.heights[best] - z)) best = f;
    levels.floor_of[i] = best;
  }
  return levels;
}

}  // namespace travel::report
