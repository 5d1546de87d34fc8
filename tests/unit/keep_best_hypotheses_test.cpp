#include <gtest/gtest.h>

#include "common/pipeline/ranking.hpp"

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

// The coordinator keeps an episode's hypotheses as a table and turns only the written ones
// into Hypothesis values: the same ones, scores and choices as keeping from the whole list.
TEST(KeepBestHypotheses, FromATableKeepsWhatTheListKeeps) {
  std::vector<Hypothesis> all;
  for (const char* g : {"a", "b", "c", "d", "e"}) all.push_back({g, 0.5, {"s", g}, 10.0, 1.0});
  const HypothesisTable table = HypothesisTable::of(all);
  MethodOptions options;
  options.keep_hypotheses = 2;
  for (const auto mode : {HypothesisMode::kAllNodes, HypothesisMode::kTopK}) {
    options.hypotheses = mode;
    EpisodeResult from_list, from_table;
    from_list.hypotheses = all;
    for (auto* r : {&from_list, &from_table}) {
      r->scores = {0.1, 0.9, 0.5, 0.9, 0.2};
      r->chosen = {3, 1, 4};
    }
    EXPECT_EQ(keep_written_hypotheses(from_table, table, options), keep_written_hypotheses(from_list, options));
    ASSERT_EQ(from_table.hypotheses.size(), from_list.hypotheses.size());
    for (size_t h = 0; h < from_list.hypotheses.size(); ++h) {
      EXPECT_EQ(from_table.hypotheses[h].goal, from_list.hypotheses[h].goal);
      EXPECT_EQ(from_table.hypotheses[h].path, from_list.hypotheses[h].path);
    }
    EXPECT_EQ(from_table.scores, from_list.scores);
    EXPECT_EQ(from_table.chosen, from_list.chosen);
  }
}

}  // namespace
}  // namespace travel
