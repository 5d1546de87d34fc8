#include "common/env/nav_graph.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

namespace travel {
namespace {

TEST(NavGraph, LineGraphDistancesAndBothRouteTrees) {
  NavGraph g("s", {"a", "b", "c"}, {{0, 0, 0}, {3, 0, 0}, {3, 4, 0}}, {{0, 1}, {1, 2}});
  EXPECT_EQ(g.neighbours(1), (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(g.distance("a", "c"), 7.0);
  for (const auto& tree : {g.shortest_routes(0), g.bfs(0)}) {
    EXPECT_EQ(g.path_to(tree, 2), (Path{"a", "b", "c"}));
    EXPECT_EQ(tree.hops, (std::vector<int>{0, 1, 2}));
  }
}

// R2R's reference paths are the shortest routes in metres, not the fewest steps: from "a" to
// "d" the two steps over "x" take 2 sqrt(29) = 10.77 m, the three over "b" and "c" 4.24 m.
TEST(NavGraph, RoutesAreShortestInMetresNotInSteps) {
  NavGraph g("s", {"a", "x", "d", "b", "c"}, {{0, 0, 0}, {2, 5, 0}, {4, 0, 0}, {1, 0.5, 0}, {3, 0.5, 0}},
             {{0, 1}, {1, 2}, {0, 3}, {3, 4}, {4, 2}});
  const auto tree = g.shortest_routes(0);
  EXPECT_EQ(g.path_to(tree, 2), (Path{"a", "b", "c", "d"}));
  EXPECT_EQ(tree.hops[2], 3);
  EXPECT_NEAR(g.distance("a", "d"), 2 + 2 * std::sqrt(1.25), 1e-12);
  EXPECT_EQ(g.path_to(tree, 1), (Path{"a", "x"}));
  EXPECT_EQ(tree.parent[0], -1);
  EXPECT_EQ(g.path_to(g.bfs(0), 2), (Path{"a", "x", "d"}));
}

TEST(NavGraph, AnUnreachableNodeHasNoRoute) {
  NavGraph g("s", {"a", "b", "c"}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1}});
  for (const auto& tree : {g.shortest_routes(0), g.bfs(0)}) {
    EXPECT_EQ(tree.hops[2], -1);
    EXPECT_EQ(tree.parent[2], -1);
    EXPECT_TRUE(g.path_to(tree, 2).empty());
  }
}

// A 6 x 6 grid with jittered positions, a few edges missing and one node cut off.
NavGraph jittered_grid() {
  std::vector<ViewpointId> ids;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < 36; ++i) {
    ids.push_back("n" + std::to_string(i));
    positions.emplace_back(i % 6 + 0.1 * ((i * 7) % 5), i / 6 + 0.13 * ((i * 3) % 4), 0.05 * (i % 3));
  }
  for (int i = 0; i < 35; ++i) {
    if (i == 35 - 1 || i % 6 == 5 || i % 7 == 3) continue;
    edges.emplace_back(i, i + 1);
    if (i + 6 < 35 && i % 5 != 2) edges.emplace_back(i, i + 6);
  }
  return NavGraph("grid", std::move(ids), std::move(positions), edges);
}

TEST(NavGraph, DistancesAgreeWithFloydWarshallWhateverThreadAsksFirst) {
  const NavGraph g = jittered_grid();
  const int n = g.size();
  std::vector<double> d(static_cast<size_t>(n * n), std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i) {
    d[i * n + i] = 0.0;
    for (int j : g.neighbours(i)) d[i * n + j] = (g.position(i) - g.position(j)).norm();
  }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) d[i * n + j] = std::min(d[i * n + j], d[i * n + k] + d[k * n + j]);

  const NavGraph once = jittered_grid();  // asked from several threads at once, starts in any order
  std::vector<std::thread> threads;
  std::vector<std::vector<double>> seen(4, std::vector<double>(static_cast<size_t>(n * n)));
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      const int stride = std::array{1, 5, 7, 11}[t];  // coprime with 36 * 36: every pair once
      for (int k = 0; k < n * n; ++k) {
        const int pair = (k * stride + t * 11) % (n * n);
        seen[t][pair] = once.distance(pair / n, pair % n);
      }
    });
  for (auto& thread : threads) thread.join();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (std::isinf(d[i * n + j])) {
        EXPECT_TRUE(std::isinf(g.distance(i, j))) << i << " -> " << j;
      } else {
        EXPECT_NEAR(g.distance(i, j), d[i * n + j], 1e-9) << i << " -> " << j;
      }
      for (int t = 0; t < 4; ++t) ASSERT_EQ(seen[t][i * n + j], g.distance(i, j)) << "thread " << t;
    }
  EXPECT_TRUE(std::isinf(g.distance(0, 35))) << "the cut-off node";
}

}  // namespace
}  // namespace travel
