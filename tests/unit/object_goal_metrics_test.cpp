// REVERIE's metrics, the worked example of common/metrics/object_goal_metrics.hpp.
#include "common/metrics/object_goal_metrics.hpp"

#include <gtest/gtest.h>

#include <set>

namespace travel::metrics {
namespace {

// a - b - c - d, one metre apart.
NavGraph line() {
  return NavGraph("line", {"a", "b", "c", "d"}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, {{0, 1}, {1, 2}, {2, 3}});
}

const Path kReference{"a", "b", "c"};
constexpr int kTarget = 7;

TargetVisible seen_from(std::set<ViewpointId> viewpoints) {
  return [viewpoints](const ViewpointId& vp) { return viewpoints.count(vp) > 0; };
}

TEST(ObjectGoalMetrics, SuccessIsTheTargetSeenFromTheStopNotTheDistanceToTheGoal) {
  const NavGraph g = line();
  const PathMetrics past = evaluate_object_goal(g, {"a", "b", "c", "d"}, kReference, seen_from({"c", "d"}), kTarget, {});
  EXPECT_TRUE(past.object_goal);
  EXPECT_TRUE(past.sr);
  EXPECT_TRUE(past.osr);
  EXPECT_DOUBLE_EQ(past.spl, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(past.sdtw, past.ndtw);
  EXPECT_FALSE(past.rgs);  // pointed at nothing
  EXPECT_DOUBLE_EQ(past.rgspl, 0.0);
  EXPECT_DOUBLE_EQ(past.ne, 1.0);  // NE stays against the reference's goal

  // Within 3 m of the goal, which R2R counts a success, but the target is not in view.
  const PathMetrics short_of = evaluate_object_goal(g, {"a", "b"}, kReference, seen_from({"c", "d"}), kTarget, kTarget);
  EXPECT_FALSE(short_of.sr);
  EXPECT_FALSE(short_of.osr);
  EXPECT_DOUBLE_EQ(short_of.spl, 0.0);
  EXPECT_DOUBLE_EQ(short_of.sdtw, 0.0);
  EXPECT_TRUE(short_of.rgs);  // grounding is scored wherever the agent stopped
  EXPECT_DOUBLE_EQ(short_of.rgspl, 1.0);
}

TEST(ObjectGoalMetrics, OracleSuccessAndTheLengthRatioOfRemoteGrounding) {
  const NavGraph g = line();
  const PathMetrics back = evaluate_object_goal(g, {"a", "b", "c", "d", "c"}, kReference, seen_from({"d"}), kTarget, kTarget);
  EXPECT_FALSE(back.sr);
  EXPECT_TRUE(back.osr);
  EXPECT_DOUBLE_EQ(back.tl, 4.0);
  EXPECT_TRUE(back.rgs);
  EXPECT_DOUBLE_EQ(back.rgspl, 2.0 / 4.0);
  const PathMetrics wrong = evaluate_object_goal(g, {"a", "b", "c"}, kReference, seen_from({"c"}), kTarget, kTarget + 1);
  EXPECT_TRUE(wrong.sr);
  EXPECT_DOUBLE_EQ(wrong.spl, 1.0);
  EXPECT_FALSE(wrong.rgs);
  EXPECT_DOUBLE_EQ(wrong.rgspl, 0.0);
}

TEST(ObjectGoalMetrics, AStartFromWhichTheTargetIsSeenSucceedsWithoutMoving) {
  const NavGraph g = line();
  const PathMetrics stay = evaluate_object_goal(g, {"a"}, {"a", "b"}, seen_from({"a"}), kTarget, {});
  EXPECT_TRUE(stay.sr);
  EXPECT_DOUBLE_EQ(stay.spl, 1.0);
}

}  // namespace
}  // namespace travel::metrics
