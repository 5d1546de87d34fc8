#include "common/method/hypotheses.hpp"

#include <cmath>
#include <map>
#include <gtest/gtest.h>

#include "common/core/error.hpp"
#include "common/method/hypothesis_table.hpp"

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
  const auto set = plan_hypotheses(g, "a", {{"d", 0.9}, {"f", 0.5}}, 2, Routes::kMetres);
  ASSERT_EQ(set.hypotheses.size(), 2u);
  EXPECT_EQ(set.hypotheses[0].path, (Path{"a", "b", "c", "d"}));
  EXPECT_EQ(set.hypotheses[1].path, (Path{"a", "e", "f"}));
  EXPECT_DOUBLE_EQ(set.hypotheses[0].goal_score, 0.9);
}

TEST(Hypotheses, TiesGoToLowerIndexedNodes) {
  // a->c: a-b-c and a-e-c are both 2 hops and 2 m; b comes before e in the map's order.
  NavGraph g("s", {"a", "b", "e", "c"}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1}, {0, 2}, {1, 3}, {2, 3}});
  for (const Routes routes : {Routes::kMetres, Routes::kSteps}) {
    const auto set = plan_hypotheses(g, "a", {{"c", 1.0}}, 1, routes);
    ASSERT_EQ(set.hypotheses.size(), 1u);
    EXPECT_EQ(set.hypotheses[0].path, (Path{"a", "b", "c"})) << to_string(routes);
  }
}

// a->d: over x it is 2 steps but 10.77 m, over b and c 3 steps and 4.24 m (R2R's reference
// paths are the latter kind: shortest in metres).
NavGraph detour() {
  return NavGraph("s", {"a", "x", "d", "b", "c"}, {{0, 0, 0}, {2, 5, 0}, {4, 0, 0}, {1, 0.5, 0}, {3, 0.5, 0}},
                  {{0, 1}, {1, 2}, {0, 3}, {3, 4}, {4, 2}});
}

TEST(Hypotheses, RoutesAreShortestInMetresOrInSteps) {
  const NavGraph g = detour();
  EXPECT_EQ(plan_hypotheses(g, "a", {{"d", 1.0}}, 1, Routes::kMetres).hypotheses.at(0).path,
            (Path{"a", "b", "c", "d"}));
  EXPECT_EQ(plan_hypotheses(g, "a", {{"d", 1.0}}, 1, Routes::kSteps).hypotheses.at(0).path, (Path{"a", "x", "d"}));
  // all_nodes counts max_hops in the steps of each node's route: d is 3 steps away in metres.
  const std::vector<double> scores(static_cast<size_t>(g.size()), 0.0);
  const auto goals = [&](Routes routes) {
    std::vector<std::string> out;
    for (const auto& h : plan_all_hypotheses(g, "a", scores, 2, routes).table.hypotheses()) out.push_back(h.goal);
    return out;
  };
  EXPECT_EQ(goals(Routes::kMetres), (std::vector<std::string>{"x", "b", "c"}));
  EXPECT_EQ(goals(Routes::kSteps), (std::vector<std::string>{"x", "d", "b", "c"}));
  EXPECT_EQ(parse_routes("steps"), Routes::kSteps);
  EXPECT_EQ(parse_routes(to_string(Routes::kMetres)), Routes::kMetres);
  EXPECT_THROW(parse_routes("hops"), Error);
}

TEST(Hypotheses, DropsPathsShorterThanTheLandmarks) {
  const NavGraph g = diamond();
  const auto set = plan_hypotheses(g, "a", {{"d", 0.9}, {"b", 0.8}}, 3, Routes::kMetres);
  ASSERT_EQ(set.hypotheses.size(), 1u);
  EXPECT_EQ(set.hypotheses[0].goal, "d");
  EXPECT_FALSE(set.kept_short);
}

TEST(Hypotheses, KeepsShortPathsWhenAllAreShort) {
  const NavGraph g = diamond();
  const auto set = plan_hypotheses(g, "a", {{"b", 0.8}}, 5, Routes::kMetres);
  ASSERT_EQ(set.hypotheses.size(), 1u);
  EXPECT_TRUE(set.kept_short);
}

TEST(Hypotheses, UnreachableGoalsAndStartsOffTheMap) {
  const NavGraph g = diamond();
  EXPECT_TRUE(plan_hypotheses(g, "a", {{"island", 1.0}}, 1, Routes::kMetres).hypotheses.empty());
  EXPECT_FALSE(plan_hypotheses(g, "a", {{"island", 1.0}}, 1, Routes::kMetres).problem.empty());
  EXPECT_NE(plan_hypotheses(g, "nowhere", {{"d", 1.0}}, 1, Routes::kMetres).problem.find("nowhere"), std::string::npos);
}

}  // namespace
}  // namespace travel

namespace travel {
namespace {

TEST(AllNodeHypotheses, EveryNodeWithinReachIsAGoal) {
  const NavGraph g = diamond();
  const auto plan = plan_all_hypotheses(g, "a", node_scores(g, {{"d", 0.9}}), 2, Routes::kMetres);
  EXPECT_TRUE(plan.problem.empty());
  EXPECT_FALSE(plan.kept_short);
  // Within 2 hops of a: b, c, e, f (d is 3 hops away, island unreachable).
  std::vector<std::string> goals;
  for (const auto& h : plan.table.hypotheses()) goals.push_back(h.goal);
  EXPECT_EQ(goals, (std::vector<std::string>{"b", "c", "e", "f"}));
  EXPECT_DOUBLE_EQ(plan.table.goal_scores[0], 0.0);
  const auto with_d = plan_all_hypotheses(g, "a", node_scores(g, {{"d", 0.9}}), 3, Routes::kMetres);
  const std::vector<Hypothesis> hypotheses = with_d.table.hypotheses();
  ASSERT_EQ(hypotheses.size(), 5u);
  EXPECT_EQ(hypotheses[2].goal, "d");  // map order
  EXPECT_DOUBLE_EQ(hypotheses[2].goal_score, 0.9);
  EXPECT_EQ(hypotheses[2].path, (Path{"a", "b", "c", "d"}));
  const NavGraph::RouteTree tree = g.shortest_routes(g.index_of("a"));
  for (const auto& h : hypotheses) EXPECT_EQ(h.path, g.path_to(tree, g.index_of(h.goal))) << h.goal;
  // Written straight from the tree, it is the table of() makes of those hypotheses.
  const HypothesisTable of = HypothesisTable::of(hypotheses);
  EXPECT_EQ(with_d.table.nodes, of.nodes);
  EXPECT_EQ(with_d.table.path_nodes, of.path_nodes);
  EXPECT_EQ(with_d.table.path_ends, of.path_ends);
  EXPECT_EQ(with_d.table.goals, of.goals);
  EXPECT_TRUE(with_d.table.problem().empty()) << with_d.table.problem();
}

TEST(AllNodeHypotheses, AStartOffTheMapOrAloneHasNoHypotheses) {
  const NavGraph g = diamond();
  const std::vector<double> scores(static_cast<size_t>(g.size()), 0.5);
  const auto nowhere = plan_all_hypotheses(g, "nowhere", scores, 3, Routes::kMetres);
  EXPECT_EQ(nowhere.table.size(), 0u);
  EXPECT_NE(nowhere.problem.find("nowhere"), std::string::npos);
  const auto alone = plan_all_hypotheses(g, "island", scores, 3, Routes::kMetres);
  EXPECT_EQ(alone.table.size(), 0u);
  EXPECT_FALSE(alone.problem.empty());
  EXPECT_TRUE(alone.table.problem().empty());
  EXPECT_THROW(plan_all_hypotheses(g, "a", std::vector<double>{0.5}, 3, Routes::kMetres), Error);
}

TEST(AllNodeHypotheses, NodeScoresInMapOrder) {
  const NavGraph g = diamond();
  // A node's first score counts; a goal off the map is ignored.
  const std::vector<ScoredNode> goals{{"d", 0.9}, {"b", 0.4}, {"d", 0.1}, {"elsewhere", 2.0}};
  const std::vector<double> scores = node_scores(g, goals);
  ASSERT_EQ(scores.size(), static_cast<size_t>(g.size()));
  EXPECT_DOUBLE_EQ(scores[g.index_of("d")], 0.9);
  EXPECT_DOUBLE_EQ(scores[g.index_of("b")], 0.4);
  EXPECT_DOUBLE_EQ(scores[g.index_of("c")], 0.0);
}

// The table's geometry, against values worked out by hand: the first step's bearing (0 towards
// +y, clockwise) less the start heading, the goal's height above the start and the path's
// length; and each
// hypothesis's own path_geometry agrees with it to the bit.
TEST(AllNodeHypotheses, TheTableHasEachHypothesisGeometry) {
  NavGraph g("s", {"a", "b", "c", "d"}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 3}, {1, 2, -1}}, {{0, 1}, {0, 2}, {2, 3}});
  auto plan = plan_all_hypotheses(g, "a", std::vector<double>(4, 0.0), 3, Routes::kMetres);
  const double heading_deg = 0.3 * 180.0 / M_PI;  // 17.19 degrees clockwise of +y
  describe_geometry(g, 0.3, plan.table);
  std::vector<Hypothesis> hypotheses = plan.table.hypotheses();
  ASSERT_EQ(hypotheses.size(), 3u);
  // a -> b is due +x (bearing 90); a -> c, and d by way of c, due +y (bearing 0).
  const std::map<std::string, std::pair<double, double>> by_hand{
      {"b", {90.0 - heading_deg, 0.0}}, {"c", {-heading_deg, 3.0}}, {"d", {-heading_deg, -1.0}}};
  const std::map<std::string, double> metres{{"b", 1.0}, {"c", std::sqrt(10.0)}, {"d", std::sqrt(10.0) + std::sqrt(18.0)}};
  for (size_t h = 0; h < hypotheses.size(); ++h) {
    const auto& [turn, rise] = by_hand.at(hypotheses[h].goal);
    EXPECT_NEAR(plan.table.first_turn_deg[h], turn, 1e-9) << hypotheses[h].goal;
    EXPECT_NEAR(plan.table.rise[h], rise, 1e-12) << hypotheses[h].goal;
    EXPECT_NEAR(plan.table.metres[h], metres.at(hypotheses[h].goal), 1e-12) << hypotheses[h].goal;
    std::vector<int> path;
    for (const auto& vp : hypotheses[h].path) path.push_back(g.require_index(vp));
    const PathGeometry one = path_geometry(g, 0.3, path);
    EXPECT_EQ(plan.table.first_turn_deg[h], one.first_turn_deg) << hypotheses[h].goal;
    EXPECT_EQ(plan.table.rise[h], one.rise) << hypotheses[h].goal;
    EXPECT_EQ(plan.table.metres[h], one.metres) << hypotheses[h].goal;
  }
}

TEST(Geometry, FirstTurnAndRise) {
  // Start at the origin facing +y (heading 0); b is to the right (+x), c ahead and one floor up.
  NavGraph g("s", {"a", "b", "c"}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 3}}, {{0, 1}, {0, 2}});
  const PathGeometry right = path_geometry(g, 0.0, {0, 1});
  EXPECT_NEAR(right.first_turn_deg, 90.0, 1e-9);
  EXPECT_NEAR(right.rise, 0.0, 1e-12);
  const PathGeometry ahead = path_geometry(g, 0.0, {0, 2});
  EXPECT_NEAR(ahead.first_turn_deg, 0.0, 1e-9);
  EXPECT_NEAR(ahead.rise, 3.0, 1e-12);
  // Facing +x (heading pi/2), c is on the left.
  EXPECT_NEAR(path_geometry(g, 1.5707963267948966, {0, 2}).first_turn_deg, -90.0, 1e-9);
}

}  // namespace
}  // namespace travel
