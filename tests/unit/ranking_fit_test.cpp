#include "common/method/ranking_fit.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace travel
