#include <gtest/gtest.h>

#include "common/pipeline/stages.hpp"

namespace travel {
namespace {

TEST(KeepBestHypotheses, KeepsTheBestAndTheChosenAndRemapsChoices) {
  EpisodeResult r;
  for (const char* g : {"a", "b", "c", "d", "e"}) r.hypotheses.push_back({g, 0, {g}});
  r.grounding.assign(5, GroundingMatrix{});
  r.scores = {0.1, 0.9, 0.5, 0.9, 0.2};
  r.chosen = {3, 1, 4};  // 4 is not among the best two, but was chosen
  EXPECT_EQ(keep_best_hypotheses(r, 2), (std::vector<size_t>{1, 3, 4}));
  ASSERT_EQ(r.hypotheses.size(), 3u);
  EXPECT_EQ(r.hypotheses[0].goal, "b");
  EXPECT_EQ(r.hypotheses[1].goal, "d");
  EXPECT_EQ(r.hypotheses[2].goal, "e");
  EXPECT_EQ(r.scores, (std::vector<double>{0.9, 0.9, 0.2}));
  EXPECT_EQ(r.chosen, (std::vector<int>{1, 0, 2}));
  EXPECT_EQ(r.grounding.size(), 3u);
}

TEST(KeepBestHypotheses, FewHypothesesStayAsTheyAre) {
  EpisodeResult r;
  r.hypotheses = {{"a", 0, {"a"}}};
  r.scores = {1.0};
  r.chosen = {0};
  EXPECT_EQ(keep_best_hypotheses(r, 3), (std::vector<size_t>{0}));
  EXPECT_EQ(r.hypotheses.size(), 1u);
}

TEST(KeepBestHypotheses, OnlyAllNodesDropsAny) {
  EpisodeResult r;
  for (const char* g : {"a", "b", "c", "d"}) r.hypotheses.push_back({g, 0, {g}});
  r.scores = {0.1, 0.9, 0.5, 0.3};
  r.chosen = {1};
  MethodOptions options;
  options.keep_hypotheses = 1;
  options.hypotheses = HypothesisMode::kTopK;
  EpisodeResult top_k = r;
  EXPECT_EQ(keep_written_hypotheses(top_k, options), (std::vector<size_t>{0, 1, 2, 3}));
  EXPECT_EQ(top_k.hypotheses.size(), 4u);
  options.hypotheses = HypothesisMode::kAllNodes;
  EXPECT_EQ(keep_written_hypotheses(r, options), (std::vector<size_t>{1}));
  ASSERT_EQ(r.hypotheses.size(), 1u);
  EXPECT_EQ(r.hypotheses[0].goal, "b");
  EXPECT_EQ(r.chosen, (std::vector<int>{0}));
}

}  // namespace
}  // namespace travel
