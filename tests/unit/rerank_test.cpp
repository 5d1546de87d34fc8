#include "common/method/rerank.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "common/method/method_options.hpp"
#include "common/pipeline/ranking.hpp"

namespace travel {
namespace {

// score = the ranking's score + 2 tanh(steps - 1), on unscaled inputs.
Reranker one_unit() {
  Reranker r;
  r.top = 3;
  r.mean.assign(kRerankInputs, 0.0);
  r.scale.assign(kRerankInputs, 1.0);
  r.linear.assign(kRerankInputs, 0.0);
  r.linear[0] = 1.0;
  r.hidden = {std::vector<double>(kRerankInputs, 0.0)};
  r.hidden[0][1] = 1.0;
  r.bias = {-1.0};
  r.output = {2.0};
  return r;
}

TEST(Reranker, WorkedExample) {
  Reranker r = one_unit();
  ASSERT_EQ(r.shape_error(), "");
  const RerankInputs in = rerank_inputs(0.5, 3, 7.0, 20);
  EXPECT_DOUBLE_EQ(in[2], std::log(7.0));
  EXPECT_DOUBLE_EQ(in[3], std::log(7.0) * std::log(20.0));
  EXPECT_DOUBLE_EQ(rerank_inputs(0.0, 0, 0.0, 0)[3], std::log(0.5) * std::log(1.0));  // 0.5 m, 1 word at least
  EXPECT_NEAR(r.score(in), 0.5 + 2.0 * std::tanh(2.0), 1e-12);
  r.mean[1] = 1.0, r.scale[1] = 2.0;  // z = (3 - 1) / 2 = 1
  EXPECT_NEAR(r.score(in), 0.5 + 2.0 * std::tanh(0.0), 1e-12);
}

TEST(Reranker, ShapesThatDisagreeAreNamed) {
  Reranker r = one_unit();
  r.bias.push_back(0.0);
  EXPECT_EQ(r.shape_error(), "hidden has 1 rows, bias 2 and output 1: one each per unit");
  r = one_unit();
  r.hidden[0].pop_back();
  EXPECT_EQ(r.shape_error(), "hidden row 1 has 3 weights, not 4");
  r = one_unit();
  r.scale[0] = 0.0;
  EXPECT_EQ(r.shape_error(), "scale must be positive");
  r = one_unit();
  r.mean.clear();
  EXPECT_NE(r.shape_error().find("one number per input"), std::string::npos);
}

TEST(Reranker, BestScoringOrdersBestFirstEqualsByIndex) {
  EXPECT_EQ(best_scoring({0.1, 0.9, 0.5, 0.9}, 3), (std::vector<size_t>{1, 3, 2}));
  EXPECT_EQ(best_scoring({0.1, 0.9}, 5), (std::vector<size_t>{1, 0}));
  EXPECT_TRUE(best_scoring({}, 3).empty());
}

TEST(Reranker, TheBuiltInOneIsWhole) {
  const Reranker r = fitted_reranker();
  EXPECT_TRUE(r.active());
  EXPECT_EQ(r.shape_error(), "");
}

TEST(Reranker, ChoosesAmongTheKeepBestOnly) {
  Episode e;
  e.instruction = "Walk to the door.";
  e.reference = {"a", "b"};
  MethodOptions options;
  options.length_prior = std::make_shared<LengthPrior>(LengthPrior::fit({e}));
  options.weights.terms = {};
  options.weights[kGoalTerm] = 1.0;  // the ranking: by goal score
  options.rerank = one_unit();
  options.rerank.linear[0] = -1.0;  // the reranker: the lowest score
  options.rerank.output = {0.0};
  options.keep_hypotheses = 2;
  const std::vector<Hypothesis> hypotheses = {{"b", 0.9, {"a", "b"}}, {"c", 0.5, {"a", "c"}}, {"d", 0.1, {"a", "d"}}};
  const std::vector<GroundingMatrix> matrices(3, GroundingMatrix{{0.0, 0.0}});
  const auto choose = [&] {
    return rank_hypotheses(path_features(hypotheses), matrices, e.instruction, options, "ep_0");
  };
  Alignment a = choose();
  EXPECT_EQ(a.chosen, std::vector<int>(static_cast<size_t>(options.repeats), 1));  // not 2: beyond the keep best
  EXPECT_NEAR(a.scores[0], 0.9, 1e-12);                                           // the scores stay the ranking's
  options.rerank.top = 0;
  EXPECT_EQ(choose().chosen, std::vector<int>(static_cast<size_t>(options.repeats), 0));
  options.rerank.top = 3;
  options.hypotheses = HypothesisMode::kTopK;  // reranks all_nodes only
  EXPECT_EQ(choose().chosen, std::vector<int>(static_cast<size_t>(options.repeats), 0));
}

}  // namespace
}  // namespace travel
