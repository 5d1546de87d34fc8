#include "common/method/ranking_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/core/error.hpp"

namespace travel {
namespace {

// Episodes of 6 hypotheses with random terms; the best (nDTW 1) is the one with most turns, and
// the alignment term points away from it.
std::vector<RankingExample> examples(unsigned seed, int count) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<RankingExample> out;
  for (int i = 0; i < count; ++i) {
    RankingExample e;
    e.scan = "s" + std::to_string(i % 4);
    e.terms = Eigen::MatrixXd::Zero(6, kRankingTermCount);
    e.ndtw = Eigen::VectorXd::Constant(6, 0.2);
    Eigen::Index best = 0;
    for (Eigen::Index h = 0; h < 6; ++h) {
      for (size_t k = 0; k < kRankingTermCount; ++k) e.terms(h, static_cast<Eigen::Index>(k)) = uniform(random);
      if (e.terms(h, kTurnsTerm) > e.terms(best, kTurnsTerm)) best = h;
    }
    e.ndtw[best] = 1.0;
    e.terms(best, kAlignmentTerm) = 0.0;
    out.push_back(std::move(e));
  }
  return out;
}

double share_best(const std::vector<RankingExample>& examples, const RankingWeights& w) {
  double hits = 0;
  for (const auto& e : examples) hits += e.ndtw[static_cast<Eigen::Index>(best_hypothesis(e, w))] == 1.0 ? 1 : 0;
  return hits / static_cast<double>(examples.size());
}

// The defaults without a weight on turns.
RankingWeights without_turns() {
  RankingWeights w;
  w[kTurnsTerm] = 0.0;
  return w;
}

TEST(RankingFit, LearnsTheTermThatFindsTheBestAndGeneralises) {
  const RankingWeights start = without_turns();
  const RankingWeights fitted = fit_ranking(examples(1, 300), start);
  const auto held_out = examples(2, 300);
  EXPECT_LT(share_best(held_out, start), 0.5);
  EXPECT_GT(share_best(held_out, fitted), 0.9);
  EXPECT_GT(fitted[kTurnsTerm], 0.0);
  EXPECT_DOUBLE_EQ(fitted.goal_room, start.goal_room);
}

TEST(RankingFit, GroundedWeightsStayAtLeastZeroAndFixedOnesStay) {
  RankingFitOptions options;
  options.fixed = {kGoalTerm};
  const RankingWeights start = without_turns();
  const RankingWeights fitted = fit_ranking(examples(3, 200), start, options);
  EXPECT_EQ(fitted[kAlignmentTerm], 0.0);  // it points away from the best, but may not go below 0
  EXPECT_TRUE(fitted.monotone_in_grounding());
  EXPECT_DOUBLE_EQ(fitted[kGoalTerm], start[kGoalTerm]);
}

TEST(RankingFit, RefusesExamplesOfTheWrongShape) {
  RankingExample bad;
  bad.terms = Eigen::MatrixXd::Zero(3, 2);
  bad.ndtw = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(fit_ranking({bad}, RankingWeights{}), Error);
  EXPECT_THROW(fit_ranking({}, RankingWeights{}), Error);
}

// Episodes of 3 hypotheses that the ranking cannot tell apart, the best of them the one whose
// length is nearest 10 m: a preferred length, which no weight on the inputs can express.
std::vector<RankingExample> nearest_ten_metres(unsigned seed, int count) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> metres(2.0, 30.0), uniform(0.0, 1.0);
  std::vector<RankingExample> out;
  for (int i = 0; i < count; ++i) {
    RankingExample e;
    e.scan = "s" + std::to_string(i % 4);
    e.terms = Eigen::MatrixXd::Zero(3, kRankingTermCount);
    e.ndtw = Eigen::VectorXd::Constant(3, 0.2);
    e.steps_and_metres = Eigen::MatrixXd::Zero(3, 2);
    e.words = 20;
    Eigen::Index best = 0;
    for (Eigen::Index h = 0; h < 3; ++h) {
      e.terms(h, kTurnsTerm) = 0.01 * uniform(random);
      e.steps_and_metres.row(h) << 4, metres(random);
      if (std::abs(e.steps_and_metres(h, 1) - 10) < std::abs(e.steps_and_metres(best, 1) - 10)) best = h;
    }
    e.ndtw[best] = 1.0;
    out.push_back(std::move(e));
  }
  return out;
}

double share_reranked(const std::vector<RankingExample>& narrowed, const Reranker& r) {
  double hits = 0;
  for (const auto& e : narrowed) hits += e.ndtw[static_cast<Eigen::Index>(reranked_best(e, r))] == 1.0 ? 1 : 0;
  return hits / static_cast<double>(narrowed.size());
}

TEST(RerankFit, LearnsAPreferredLengthAmongTheBest) {
  RankingWeights only_turns;
  only_turns.terms = {};
  only_turns[kTurnsTerm] = 1.0;
  const auto train = best_of(nearest_ten_metres(1, 600), only_turns, 3);
  const auto held_out = best_of(nearest_ten_metres(2, 400), only_turns, 3);
  const Reranker r = fit_reranker(train);
  EXPECT_EQ(r.top, 3);
  EXPECT_EQ(r.hidden.size(), 8u);
  EXPECT_EQ(r.shape_error(), "");
  double ranking_best = 0;
  for (const auto& e : held_out) ranking_best += e.ndtw[0] == 1.0 ? 1 : 0;
  EXPECT_LT(ranking_best / static_cast<double>(held_out.size()), 0.5);
  EXPECT_GT(share_reranked(held_out, r), 0.85);
}

TEST(RerankFit, BestOfKeepsTheBestScoringInOrder) {
  RankingExample e;
  e.terms = Eigen::MatrixXd::Zero(4, kRankingTermCount);
  e.ndtw = Eigen::VectorXd::LinSpaced(4, 0.1, 0.4);
  e.terms.col(kTurnsTerm) << 0.1, 0.9, 0.5, 0.9;
  e.steps_and_metres = Eigen::MatrixXd::Zero(4, 2);
  e.steps_and_metres.col(1) << 1, 2, 3, 4;
  e.words = 5;
  RankingWeights only_turns;
  only_turns.terms = {};
  only_turns[kTurnsTerm] = 1.0;
  const auto narrowed = best_of({e}, only_turns, 2);
  ASSERT_EQ(narrowed.size(), 1u);
  ASSERT_EQ(narrowed[0].terms.rows(), 2);
  EXPECT_DOUBLE_EQ(narrowed[0].ndtw[0], 0.2);  // of the equal two, the earlier first
  EXPECT_DOUBLE_EQ(narrowed[0].ndtw[1], 0.4);
  ASSERT_EQ(narrowed[0].terms.cols(), static_cast<Eigen::Index>(kRerankInputs));  // the reranker's inputs
  EXPECT_DOUBLE_EQ(narrowed[0].terms(0, 0), 0.9);                                 // the score
  EXPECT_DOUBLE_EQ(narrowed[0].terms(1, 2), std::log(4.0));                       // log metres
  EXPECT_EQ(best_of({e}, only_turns, 9)[0].terms.rows(), 4);
}

}  // namespace
}  // namespace travel
