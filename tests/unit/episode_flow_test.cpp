// EpisodeFlow (common/pipeline/episode_flow.hpp): the steps an episode asks for, in order, and
// what the result keeps of each answer, driven by hand on a small graph.
#include "common/pipeline/episode_flow.hpp"

#include <gtest/gtest.h>

#include "common/core/error.hpp"
#include "common/pipeline/planning.hpp"

namespace travel {
namespace {

using Step = EpisodeFlow::Step;

//  a - b - c - d
//  |       |
//  e - f --+
NavGraph diamond() {
  return NavGraph("s", {"a", "b", "c", "d", "e", "f"}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {0, 1, 0}, {1, 1, 0}},
                  {{0, 1}, {1, 2}, {2, 3}, {0, 4}, {4, 5}, {5, 2}});
}

Episode episode() {
  Episode e;
  e.id = "ep_0";
  e.scan = "s";
  e.instruction = "walk past the table and stop at the sofa";
  e.reference = {"a", "b", "c"};
  return e;
}

std::vector<ScoredNode> ranking(const NavGraph& map) {
  std::vector<ScoredNode> out;
  for (int i = map.size() - 1; i >= 0; --i) out.push_back({map.id(i), 0.1 * (i + 1)});
  return out;
}

// Answers every grounding round with 1 for the first landmark and 0 for the other.
void ground_every_round(EpisodeFlow& flow) {
  while (flow.step() == Step::kGrounding) {
    GroundingMatrix m(2, std::vector<double>(flow.grounding_round().size(), 0.0));
    std::fill(m[0].begin(), m[0].end(), 1.0);
    flow.take_grounding(m);
  }
}

TEST(EpisodeFlow, TopKAsksForTenGoalsAndPlansToTopK) {
  const NavGraph map = diamond();
  MethodOptions options;
  options.hypotheses = HypothesisMode::kTopK;
  options.ranking = Ranking::kAlignment;
  options.top_k = 2;
  options.repeats = 2;
  EpisodeFlow flow(episode(), options);
  ASSERT_EQ(flow.step(), Step::kLandmarks);
  flow.take_landmarks({"table", "sofa"});
  ASSERT_EQ(flow.step(), Step::kRetrieval);
  EXPECT_EQ(flow.retrieval_ask().k, kRetrievedLast);
  EXPECT_FALSE(flow.retrieval_ask().node_scores);
  flow.take_retrieval({ranking(map), {}, {}, {}});
  ASSERT_EQ(flow.step(), Step::kPaths);
  EXPECT_EQ(flow.result().retrieved_last.size(), 6u);  // the map has fewer than ten nodes
  ASSERT_EQ(flow.result().goals.size(), 2u);
  EXPECT_EQ(flow.paths_ask().goals.size(), 2u);
  EXPECT_EQ(flow.paths_ask().start, "a");
  EXPECT_TRUE(flow.paths_ask().node_scores.empty());
  flow.take_paths(plan_paths(map, flow.paths_ask(), options));
  ASSERT_EQ(flow.step(), Step::kGrounding);
  ground_every_round(flow);
  ASSERT_EQ(flow.step(), Step::kRanking);
  EXPECT_EQ(flow.schedule().hypotheses().size(), 2u);
  flow.take_ranking({{0.5, 0.7}, {1, 1}});
  ASSERT_EQ(flow.step(), Step::kEvaluation);
  const EpisodeResult result = flow.take_result();
  EXPECT_EQ(result.chosen, (std::vector<int>{1, 1}));
  EXPECT_EQ(result.hypotheses.size(), 2u);
  EXPECT_EQ(result.grounding.size(), 2u);
  EXPECT_TRUE(result.usage.grounding_counted);
}

TEST(EpisodeFlow, AllNodesPlansFromEveryNodeScoreAndKeepsTheBest) {
  const NavGraph map = diamond();
  MethodOptions options;  // all_nodes: the default
  options.ranking = Ranking::kAlignment;
  options.max_hops = 3;
  options.keep_hypotheses = 2;
  options.repeats = 1;
  EpisodeFlow flow(episode(), options);
  flow.take_landmarks({"table", "sofa"});
  EXPECT_TRUE(flow.retrieval_ask().node_scores);
  RetrievalAnswer answer{ranking(map), std::vector<double>(map.size(), 0.5), {}, {}};
  flow.take_retrieval(std::move(answer));
  EXPECT_EQ(flow.paths_ask().node_scores.size(), static_cast<size_t>(map.size()));
  EXPECT_TRUE(flow.paths_ask().goals.empty());
  EXPECT_EQ(flow.result().goals.size(), static_cast<size_t>(options.top_k));
  flow.take_paths(plan_paths(map, flow.paths_ask(), options));
  ASSERT_EQ(flow.step(), Step::kGrounding);
  ground_every_round(flow);
  ASSERT_EQ(flow.step(), Step::kRanking);
  const size_t n = flow.schedule().hypotheses().size();
  ASSERT_EQ(n, 5u);  // every node but the start
  std::vector<double> scores(n, 0.0);
  scores[3] = 1.0;
  flow.take_ranking({scores, {3}});
  const EpisodeResult result = flow.take_result();
  EXPECT_EQ(result.hypotheses.size(), 2u);  // the two best, the chosen among them
  ASSERT_EQ(result.chosen.size(), 1u);
  EXPECT_EQ(result.scores[static_cast<size_t>(result.chosen[0])], 1.0);
}

TEST(EpisodeFlow, WaypointsAreAskedForAndPlannedThrough) {
  const NavGraph map = diamond();
  MethodOptions options;
  options.ranking = Ranking::kAlignment;
  options.max_hops = 1;
  options.repeats = 1;
  EpisodeFlow plain(episode(), options);
  plain.take_landmarks({"table", "sofa"});
  EXPECT_EQ(plain.retrieval_ask().waypoints, 0);
  options.waypoints = 2;
  EpisodeFlow flow(episode(), options);
  flow.take_landmarks({"table", "sofa"});
  EXPECT_EQ(flow.retrieval_ask().waypoints, 2);
  flow.take_retrieval({ranking(map), std::vector<double>(map.size(), 0.5), {"e"}, {}});
  EXPECT_EQ(flow.paths_ask().waypoints, (std::vector<ViewpointId>{"e"}));
  // Within 1 step of a: b and e; through e, f (a-e-f; a-e-a ends at the start).
  const HypothesisPlan plan = plan_paths(map, flow.paths_ask(), options);
  ASSERT_EQ(plan.table.size(), 3u);
  EXPECT_EQ(plan.table.hypothesis(2).path, (Path{"a", "e", "f"}));
}

MethodOptions rating_options(int repeats) {
  MethodOptions options;
  options.hypotheses = HypothesisMode::kTopK;
  options.ranking = Ranking::kRating;
  options.repeats = repeats;
  return options;
}

// The flow of episode() on `map` up to its rating step (`options` outlives it).
EpisodeFlow flow_to_rating(const NavGraph& map, const MethodOptions& options) {
  EpisodeFlow flow(episode(), options);
  flow.take_landmarks({"table"});
  flow.take_retrieval({ranking(map), {}, {}, {}});
  flow.take_paths(plan_paths(map, flow.paths_ask(), options));
  return flow;
}

TEST(EpisodeFlow, RatingRatesTheWholeHypotheses) {
  const NavGraph map = diamond();
  const MethodOptions options = rating_options(1);
  EpisodeFlow flow = flow_to_rating(map, options);
  ASSERT_EQ(flow.step(), Step::kRating);
  ASSERT_EQ(flow.hypotheses().size(), 3u);
  flow.take_ranking({{1, 5, 2}, {1}});
  EXPECT_EQ(flow.step(), Step::kEvaluation);
  EXPECT_EQ(flow.result().chosen, (std::vector<int>{1}));
}

TEST(EpisodeFlow, ARankingThatDoesNotFitIsNamed) {
  const NavGraph map = diamond();
  const MethodOptions options = rating_options(2);
  EpisodeFlow flow = flow_to_rating(map, options);
  EXPECT_THROW(flow.take_ranking({{1, 2}, {0, 0}}), Error);  // 2 scores for 3 hypotheses
  EXPECT_THROW(flow.take_ranking({{1, 2, 3}, {0}}), Error);  // 1 choice for 2 repeats
  try {
    flow.take_ranking({{1, 2, 3}, {0, 7}});
    FAIL() << "a choice out of range was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("choice 7 out of range"), std::string::npos);
  }
}

TEST(EpisodeFlow, AnEpisodeWithoutAPathGoesStraightToEvaluation) {
  MethodOptions options;
  Episode e = episode();
  e.reference.clear();
  EpisodeFlow flow(e, options);
  EXPECT_EQ(flow.step(), Step::kEvaluation);
  EXPECT_NE(flow.result().error.find("has no path"), std::string::npos);
}

TEST(EpisodeFlow, FailingEndsTheEpisodeAndKeepsItsUsage) {
  MethodOptions options;
  EpisodeFlow flow(episode(), options);
  EpisodeUsage usage;
  usage.stages["landmarks"].calls = 2;
  flow.add_usage(usage);
  flow.add_usage(usage);
  flow.take_landmarks({"table"});
  flow.fail("retrieval service failed");
  EXPECT_EQ(flow.step(), Step::kEvaluation);
  EXPECT_EQ(flow.result().error, "retrieval service failed");
  EXPECT_EQ(flow.result().usage.stage("landmarks").calls, 4);
}

}  // namespace
}  // namespace travel
