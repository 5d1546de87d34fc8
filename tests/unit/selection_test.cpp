#include "common/method/selection.hpp"

#include <gtest/gtest.h>

#include <set>

namespace travel {
namespace {

TEST(Selection, HighestScoreWins) {
  EXPECT_EQ(select_best({5.0 / 8, 5.0 / 7, 1.0}, 0, "e", 3), (std::vector<int>{2, 2, 2}));
}

TEST(Selection, EmptyScoresChooseNothing) { EXPECT_TRUE(select_best({}, 0, "e", 3).empty()); }

TEST(Selection, TiesAreBrokenReproduciblyPerEpisodeAndRepeat) {
  const std::vector<double> tied{0.5, 0.5, 0.5, 0.1};
  const auto first = select_best(tied, 7, "12_0", 3);
  EXPECT_EQ(first, select_best(tied, 7, "12_0", 3));
  std::set<int> seen;
  for (int e = 0; e < 200; ++e)
    for (int c : select_best(tied, 7, std::to_string(e), 3)) {
      EXPECT_LT(c, 3);
      seen.insert(c);
    }
  EXPECT_EQ(seen.size(), 3u);  // every tied hypothesis gets picked sometimes
}

}  // namespace
}  // namespace travel
