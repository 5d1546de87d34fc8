#include <gtest/gtest.h>

#include "common/pipeline/planning.hpp"

namespace travel {
namespace {

std::vector<ScoredNode> ranking(int n) {
  std::vector<ScoredNode> out;
  for (int i = 0; i < n; ++i) out.push_back({"n" + std::to_string(i), 1.0 - 0.01 * i});
  return out;
}

TEST(RetrievedLast, TopKKeepsTenAndPlansToTopK) {
  MethodOptions options;
  options.hypotheses = HypothesisMode::kTopK;
  options.top_k = 3;
  auto goals = ranking(12);
  const auto top = take_retrieved_last(goals, options);
  ASSERT_EQ(top.size(), 10u);
  EXPECT_EQ(top.front(), "n0");
  EXPECT_EQ(top.back(), "n9");
  ASSERT_EQ(goals.size(), 3u);  // the goals paths are planned to
  EXPECT_EQ(goals.back().id, "n2");
}

TEST(RetrievedLast, AllNodesKeepsEveryScoreForPlanning) {
  MethodOptions options;
  options.hypotheses = HypothesisMode::kAllNodes;
  auto goals = ranking(40);
  EXPECT_EQ(take_retrieved_last(goals, options).size(), 10u);
  EXPECT_EQ(goals.size(), 40u);
  auto few = ranking(4);
  EXPECT_EQ(take_retrieved_last(few, options).size(), 4u);  // a map smaller than 10
}

}  // namespace
}  // namespace travel
