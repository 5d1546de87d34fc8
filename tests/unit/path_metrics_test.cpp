#include "common/metrics/path_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/core/error.hpp"

namespace travel::metrics {
namespace {

// The 4 x 3 grid with unit edges of the reference implementation's tests; node "x,y".
NavGraph grid() {
  std::vector<ViewpointId> ids;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::pair<int, int>> edges;
  auto index = [](int x, int y) { return y * 4 + x; };
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      ids.push_back(std::to_string(x) + "," + std::to_string(y));
      positions.emplace_back(x, y, 0);
      if (x > 0) edges.emplace_back(index(x - 1, y), index(x, y));
      if (y > 0) edges.emplace_back(index(x, y - 1), index(x, y));
    }
  return NavGraph("grid", ids, positions, edges);
}

const Path kPrediction{"0,0", "1,0", "2,0", "3,0"};
const Path kReference{"0,0", "1,0", "2,1", "3,2"};

TEST(PathMetrics, ReferenceImplementationVectors) {
  const NavGraph g = grid();
  EXPECT_DOUBLE_EQ(dtw(g, kPrediction, kReference), 3.0);
  EXPECT_NEAR(ndtw(g, kPrediction, kReference), 0.77880078307140488, 1e-12);
  EXPECT_NEAR(evaluate_path(g, kPrediction, kReference).sdtw, 0.77880078307140488, 1e-12);
  EXPECT_DOUBLE_EQ(evaluate_path(g, {"0,0", "1,0"}, kReference).sdtw, 0.0);
}

TEST(PathMetrics, IdenticalPathsArePerfect) {
  const NavGraph g = grid();
  const PathMetrics m = evaluate_path(g, kReference, kReference);
  EXPECT_DOUBLE_EQ(m.ne, 0.0);
  EXPECT_TRUE(m.sr);
  EXPECT_TRUE(m.osr);
  EXPECT_DOUBLE_EQ(m.ndtw, 1.0);
  EXPECT_DOUBLE_EQ(m.cls, 1.0);
  // Shortest (0,0)->(3,2) is 5 but the reference steps diagonally through the grid: 1+2+2 = 5.
  EXPECT_DOUBLE_EQ(m.tl, 5.0);
  EXPECT_DOUBLE_EQ(m.spl, 1.0);
}

TEST(PathMetrics, NavigationErrorOracleAndSpl) {
  const NavGraph g = grid();
  // Goes to (3,0) then (3,1): ends 1 from the goal (3,2) after 4 metres; shortest is 5.
  const Path wander{"0,0", "1,0", "2,0", "3,0", "3,1"};
  const PathMetrics m = evaluate_path(g, wander, kReference);
  EXPECT_DOUBLE_EQ(m.ne, 1.0);
  EXPECT_TRUE(m.sr);
  EXPECT_DOUBLE_EQ(m.tl, 4.0);
  EXPECT_DOUBLE_EQ(m.spl, 1.0);  // shorter than the shortest path cannot exceed 1
  // Passes near the goal but ends far from it: oracle success without success.
  const Path overshoot{"3,2", "0,0"};
  const PathMetrics o = evaluate_path(g, overshoot, kReference);
  EXPECT_FALSE(o.sr);
  EXPECT_TRUE(o.osr);
  EXPECT_DOUBLE_EQ(o.spl, 0.0);
}

TEST(PathMetrics, ClsPenalisesLengthMismatch) {
  const NavGraph g = grid();
  // Prediction covers the reference fully (coverage 1) but is twice as long: 5 / (5 + 5) = 0.5.
  const Path reference{"0,0", "1,0", "2,0"};  // length 2
  const Path there_and_back{"0,0", "1,0", "2,0", "1,0", "2,0"};  // length 4
  EXPECT_NEAR(cls(g, there_and_back, reference), 2.0 / (2.0 + 2.0), 1e-12);
}

TEST(PathMetrics, UnknownViewpointIsAClearError) {
  const NavGraph g = grid();
  try {
    dtw(g, {"0,0", "nowhere"}, kReference);
    FAIL() << "expected travel::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere"), std::string::npos);
  }
}

}  // namespace
}  // namespace travel::metrics
