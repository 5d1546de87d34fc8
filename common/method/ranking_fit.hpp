#pragma once
// Fits the combined ranking's weights to examples (travel fit-ranking): a listwise model, the
// softmax over each episode's hypotheses of weights . terms, trained by cross-entropy against
// the soft best hypothesis (target share of hypothesis h = exp(sharpness x (nDTW_h - best
// nDTW)), normalised), with an L2 penalty, by Adam on standardised terms. The weights of the
// grounded terms are kept >= 0 (kGroundedTerms), so lazy grounding's bound holds for the result.
//
// Worked example (tests/unit/ranking_fit_test.cpp): episodes whose best hypothesis is always
// the one with the most "turns" get a clearly positive turns weight, and choose it.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/method/combined_ranking.hpp"

namespace travel {

// One episode's hypotheses: terms (hypotheses x kRankingTermCount) and each one's quality in
// [0, 1] (`ndtw`: R2R's nDTW; a REVERIE episode's SPL, common/pipeline/ranking_examples.hpp).
struct RankingExample {
  std::string scan;
  Eigen::MatrixXd terms;
  Eigen::VectorXd ndtw;
};

struct RankingFitOptions {
  double sharpness = 20.0;
  double l2 = 1e-3;  // on the standardised weights
  int steps = 400;
  double learning_rate = 0.05;
  // Terms left at their weight in `start` (e.g. goal_room-like settings a fit cannot see).
  std::vector<RankingTerm> fixed;
};

// The fitted weights; goal_room and the fixed terms are start's.
RankingWeights fit_ranking(const std::vector<RankingExample>& examples, const RankingWeights& start,
                           const RankingFitOptions& options = {});

// The index of the best-scoring hypothesis of an example under `weights` (the first of equals).
size_t best_hypothesis(const RankingExample& example, const RankingWeights& weights);

}  // namespace travel
