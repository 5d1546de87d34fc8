// Hypotheses through waypoints: each leg a shortest route, so a path longer than max_hops that
// is not the shortest route to its goal, and that turns back where the instruction does.
#include "common/method/waypoint_hypotheses.hpp"

#include <gtest/gtest.h>

#include "common/core/error.hpp"
#include "common/pipeline/planning.hpp"

namespace travel {
namespace {

// A corridor a - b - c - d, 1 m steps, with a room r off b:
//       r
//       |
//   a - b - c - d
NavGraph corridor() {
  return NavGraph("s", {"a", "b", "c", "d", "r"}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {1, 1, 0}},
                  {{0, 1}, {1, 2}, {2, 3}, {1, 4}});
}

std::vector<Path> paths_of(const HypothesisTable& t) {
  std::vector<Path> out;
  for (const auto& h : t.hypotheses()) out.push_back(h.path);
  return out;
}

TEST(WaypointHypotheses, LegsAreShortestRoutesChainedAtTheWaypoint) {
  const NavGraph g = corridor();
  const std::vector<double> scores{0.0, 0.1, 0.2, 0.3, 0.4};
  HypothesisPlan plan = plan_all_hypotheses(g, "a", scores, 2, Routes::kMetres);
  // Within 2 steps of a: b, c, r.
  ASSERT_EQ(paths_of(plan.table), (std::vector<Path>{{"a", "b"}, {"a", "b", "c"}, {"a", "b", "r"}}));
  add_waypoint_hypotheses(g, "a", {"r"}, scores, 2, Routes::kMetres, plan.table);
  ASSERT_EQ(plan.table.problem(), "");
  // Through r: every goal within 2 steps of r but the start (b, c; a is the start), r's room
  // visited and left again; a-b-r-b-c is 4 steps against max_hops 2 and not a's route to c.
  EXPECT_EQ(paths_of(plan.table), (std::vector<Path>{{"a", "b"},
                                                     {"a", "b", "c"},
                                                     {"a", "b", "r"},
                                                     {"a", "b", "r", "b"},
                                                     {"a", "b", "r", "b", "c"}}));
  EXPECT_EQ(plan.table.goal_scores, (std::vector<double>{0.1, 0.2, 0.4, 0.1, 0.2}));
}

TEST(WaypointHypotheses, KnownPathsRepeatedWaypointsAndFarOnesAreNotAddedAgain) {
  const NavGraph g = corridor();
  const std::vector<double> scores(5, 0.0);
  HypothesisPlan plan = plan_all_hypotheses(g, "a", scores, 3, Routes::kMetres);
  const size_t direct = plan.table.size();  // b, c, d, r
  ASSERT_EQ(direct, 4u);
  // Through b: b's goals c, d, r are a's own routes (a-b-c, a-b-c-d, a-b-r), so nothing new; the
  // start is skipped, and b again is a repeat.
  add_waypoint_hypotheses(g, "a", {"b", "a", "b"}, scores, 3, Routes::kMetres, plan.table);
  EXPECT_EQ(plan.table.size(), direct);
  // d is 3 steps from a: within max_hops 3, its legs back are new, in map order of their goals
  // (b, c, r; a is the start).
  add_waypoint_hypotheses(g, "a", {"d"}, scores, 3, Routes::kMetres, plan.table);
  const auto paths = paths_of(plan.table);
  ASSERT_EQ(paths.size(), direct + 3);
  EXPECT_EQ(paths[direct], (Path{"a", "b", "c", "d", "c", "b"}));
  EXPECT_EQ(paths[direct + 1], (Path{"a", "b", "c", "d", "c"}));
  EXPECT_EQ(paths[direct + 2], (Path{"a", "b", "c", "d", "c", "b", "r"}));
  // Beyond max_hops of the start a waypoint is skipped.
  HypothesisPlan near = plan_all_hypotheses(g, "a", scores, 2, Routes::kMetres);
  const size_t before = near.table.size();
  add_waypoint_hypotheses(g, "a", {"d"}, scores, 2, Routes::kMetres, near.table);
  EXPECT_EQ(near.table.size(), before);
}

TEST(WaypointHypotheses, AWaypointOffTheMapIsNamed) {
  const NavGraph g = corridor();
  const std::vector<double> scores(5, 0.0);
  HypothesisPlan plan = plan_all_hypotheses(g, "a", scores, 2, Routes::kMetres);
  try {
    add_waypoint_hypotheses(g, "a", {"nowhere"}, scores, 2, Routes::kMetres, plan.table);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "waypoint nowhere is not on the planning map of s");
  }
}

TEST(WaypointHypotheses, ThePlanningStageAddsThemAndDescribesTheirGeometry) {
  const NavGraph g = corridor();
  MethodOptions options;
  options.max_hops = 2;
  const std::vector<double> scores(5, 0.0);
  const HypothesisPlan without = plan_stage(g, "a", 0.0, scores, options);
  const HypothesisPlan with = plan_stage(g, "a", 0.0, scores, options, {"r"});
  EXPECT_EQ(with.table.size(), without.table.size() + 2);
  EXPECT_EQ(with.table.problem(), "");
  // The simulator's heading 0 faces +y; a's first step goes +x: a right turn of 90 degrees.
  for (double turn : with.table.first_turn_deg) EXPECT_NEAR(turn, 90.0, 1e-9);
}

}  // namespace
}  // namespace travel
