#pragma once
// Fits the combined ranking's weights to examples (travel fit-ranking): a listwise model, the
// softmax over each episode's hypotheses of weights . terms, trained by cross-entropy against
// the soft best hypothesis (target share of hypothesis h = exp(sharpness x (nDTW_h - best
// nDTW)), normalised), with an L2 penalty, by Adam on standardised terms. The weights of the
// grounded terms are kept >= 0 (kGroundedTerms), so lazy grounding's bound holds for the result.
//
// Worked example (tests/unit/ranking_fit_test.cpp): episodes whose best hypothesis is always
// the one with the most "turns" get a clearly positive turns weight, and choose it; a reranker
// learns a preferred length (the path nearest 10 m), which no weight on its inputs can express.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/method/combined_ranking.hpp"
#include "common/method/rerank.hpp"

namespace travel {

// One episode's hypotheses: terms (hypotheses x kRankingTermCount) and each one's quality in
// [0, 1] (`ndtw`: R2R's nDTW; a REVERIE episode's SPL, common/pipeline/ranking_examples.hpp);
// and what the reranker reads besides the score: each one's steps and metres, and the
// instruction's words (rerank.hpp).
struct RankingExample {
  std::string scan;
  Eigen::MatrixXd terms;
  Eigen::VectorXd ndtw;
  Eigen::MatrixXd steps_and_metres;  // hypotheses x 2
  int words = 0;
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

// The reranker (rerank.hpp) by the same listwise loss: a network of `units` tanh units beside
// a linear part, from a seeded start, all of it under the L2 penalty.
struct RerankFitOptions {
  int top = 3;
  int units = 8;
  double sharpness = 20.0;
  double l2 = 1e-3;
  int steps = 600;
  double learning_rate = 0.01;
  unsigned seed = 1;
};

// Each example narrowed to its `top` best-scoring hypotheses under `weights`, best first: what
// a reranker chooses among, with their rerank_inputs as the terms.
std::vector<RankingExample> best_of(const std::vector<RankingExample>& examples, const RankingWeights& weights,
                                    int top);

// Fitted on narrowed examples (best_of); its top is options.top.
Reranker fit_reranker(const std::vector<RankingExample>& narrowed, const RerankFitOptions& options = {});

// The index of the hypothesis of a narrowed example that `rerank` chooses (the first of equals).
size_t reranked_best(const RankingExample& narrowed, const Reranker& rerank);

}  // namespace travel
