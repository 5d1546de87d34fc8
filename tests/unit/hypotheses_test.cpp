#include "common/method/hypotheses.hpp"

#include <gtest/gtest.h>

#include "common/core/error.hpp"

namespace travel {
namespace {

//  a - b - c - d
//  |       |
//  e - f --+      a->d is a-b-c-d (3 hops); a-e-f-c-d is longer.
NavGraph diamond() {
  return NavGraph("s", {"a", "b", "c", "d", "e", "f", "island"},
                  {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {0, 1, 0}, {1, 1, 0}, {9, 9, 0}},
                  {{0, 1}, {1, 2}, {2, 3}, {0, 4}, {4, 5}, {5, 2}});
}

TEST(Hypotheses, ShortestPathPerGoal) {
  const NavGraph g = diamond();
  const auto set = plan_hypotheses(g, "a", {{"d", 0.9}, {"f", 0.5}}, 2);
  ASSERT_EQ(set.hypotheses.size(), 2u);
  EXPECT_EQ(set.hypotheses[0].path, (Path{"a", "b", "c", "d"}));
  EXPECT_EQ(set.hypotheses[1].path, (Path{"a", "e", "f"}));
  EXPECT_DOUBLE_EQ(set.hypotheses[0].goal_score, 0.9);
}

TEST(Hypotheses, TiesGoToLowerIndexedNodes) {
  // a->c: a-b-c and a-e-c are both 2 hops; b comes before e in the map's order.
  NavGraph g("s", {"a", "b", "e", "c"}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1}, {0, 2}, {1, 3}, {2, 3}});
  const auto set = plan_hypotheses(g, "a", {{"c", 1.0}}, 1);
  ASSERT_EQ(set.hypotheses.size(), 1u);
  EXPECT_EQ(set.hypotheses[0].path, (Path{"a", "b", "c"}));
}

TEST(Hypotheses, DropsPathsShorterThanTheLandmarks) {
  const NavGraph g = diamond();
  const auto set = plan_hypotheses(g, "a", {{"d", 0.9}, {"b", 0.8}}, 3);
  ASSERT_EQ(set.hypotheses.size(), 1u);
  EXPECT_EQ(set.hypotheses[0].goal, "d");
  EXPECT_FALSE(set.kept_short);
}

TEST(Hypotheses, KeepsShortPathsWhenAllAreShort) {
  const NavGraph g = diamond();
  const auto set = plan_hypotheses(g, "a", {{"b", 0.8}}, 5);
  ASSERT_EQ(set.hypotheses.size(), 1u);
  EXPECT_TRUE(set.kept_short);
}

TEST(Hypotheses, UnreachableGoalsAndStartsOffTheMap) {
  const NavGraph g = diamond();
  EXPECT_TRUE(plan_hypotheses(g, "a", {{"island", 1.0}}, 1).hypotheses.empty());
  EXPECT_FALSE(plan_hypotheses(g, "a", {{"island", 1.0}}, 1).problem.empty());
  EXPECT_NE(plan_hypotheses(g, "nowhere", {{"d", 1.0}}, 1).problem.find("nowhere"), std::string::npos);
}

}  // namespace
}  // namespace travel

namespace travel {
namespace {

TEST(AllNodeHypotheses, EveryNodeWithinReachIsAGoal) {
  const NavGraph g = diamond();
  const auto set = plan_all_hypotheses(g, "a", {{"d", 0.9}}, 2, 0);
  // Within 2 hops of a: b, c, e, f (d is 3 hops away, island unreachable).
  std::vector<std::string> goals;
  for (const auto& h : set.hypotheses) goals.push_back(h.goal);
  EXPECT_EQ(goals, (std::vector<std::string>{"b", "c", "e", "f"}));
  EXPECT_DOUBLE_EQ(set.hypotheses[0].goal_score, 0.0);
  const auto with_d = plan_all_hypotheses(g, "a", {{"d", 0.9}}, 3, 0);
  ASSERT_EQ(with_d.hypotheses.size(), 5u);
  EXPECT_EQ(with_d.hypotheses[2].goal, "d");  // map order
  EXPECT_DOUBLE_EQ(with_d.hypotheses[2].goal_score, 0.9);
  EXPECT_EQ(with_d.hypotheses[2].path, (Path{"a", "b", "c", "d"}));
}

TEST(AllNodeHypotheses, NodeScoresInMapOrderPlanWhatTheGoalsPlan) {
  const NavGraph g = diamond();
  // A node's first score counts; a goal off the map is ignored.
  const std::vector<ScoredNode> goals{{"d", 0.9}, {"b", 0.4}, {"d", 0.1}, {"elsewhere", 2.0}};
  const std::vector<double> scores = node_scores(g, goals);
  ASSERT_EQ(scores.size(), static_cast<size_t>(g.size()));
  EXPECT_DOUBLE_EQ(scores[g.index_of("d")], 0.9);
  EXPECT_DOUBLE_EQ(scores[g.index_of("b")], 0.4);
  EXPECT_DOUBLE_EQ(scores[g.index_of("c")], 0.0);
  const auto from_goals = plan_all_hypotheses(g, "a", goals, 3, 0);
  const auto from_scores = plan_all_hypotheses(g, "a", scores, 3, 0);
  ASSERT_EQ(from_goals.hypotheses.size(), from_scores.hypotheses.size());
  for (size_t i = 0; i < from_goals.hypotheses.size(); ++i) {
    EXPECT_EQ(from_goals.hypotheses[i].goal, from_scores.hypotheses[i].goal);
    EXPECT_EQ(from_goals.hypotheses[i].goal_score, from_scores.hypotheses[i].goal_score);
    EXPECT_EQ(from_goals.hypotheses[i].path, from_scores.hypotheses[i].path);
  }
  EXPECT_THROW(plan_all_hypotheses(g, "a", std::vector<double>{0.5}, 3, 0), Error);
}

TEST(Geometry, FirstTurnAndRise) {
  // Start at the origin facing +y (heading 0); b is to the right (+x), c ahead and one floor up.
  NavGraph g("s", {"a", "b", "c"}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 3}}, {{0, 1}, {0, 2}});
  Hypothesis right{"b", 0, {"a", "b"}};
  describe_geometry(g, 0.0, right);
  EXPECT_NEAR(right.first_turn_deg, 90.0, 1e-9);
  EXPECT_NEAR(right.rise, 0.0, 1e-12);
  Hypothesis ahead{"c", 0, {"a", "c"}};
  describe_geometry(g, 0.0, ahead);
  EXPECT_NEAR(ahead.first_turn_deg, 0.0, 1e-9);
  EXPECT_NEAR(ahead.rise, 3.0, 1e-12);
  // Facing +x (heading pi/2), c is on the left.
  describe_geometry(g, 1.5707963267948966, ahead);
  EXPECT_NEAR(ahead.first_turn_deg, -90.0, 1e-9);
}

}  // namespace
}  // namespace travel
