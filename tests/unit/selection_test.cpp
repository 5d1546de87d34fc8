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

// Each repeat draws its own tie break, the seed changes the draws, and a repeat's choice does not
// depend on how many repeats were asked for.
TEST(Selection, EachRepeatAndSeedDrawsItsOwnTieBreak) {
  const std::vector<double> tied{0.5, 0.5, 0.5, 0.5};
  int repeats_differ = 0, seeds_differ = 0;
  for (int e = 0; e < 100; ++e) {
    const std::string episode = std::to_string(e) + "_0";
    const auto choices = select_best(tied, 7, episode, 3);
    ASSERT_EQ(choices.size(), 3u);
    repeats_differ += !(choices[0] == choices[1] && choices[1] == choices[2]);
    seeds_differ += choices != select_best(tied, 8, episode, 3);
    EXPECT_EQ(select_best(tied, 7, episode, 1)[0], choices[0]) << episode;
    EXPECT_EQ(select_best(tied, 7, episode, 5)[2], choices[2]) << episode;
  }
  // Independent draws over 4 tied: all three repeats agree 1 time in 16, two seeds 1 in 64.
  EXPECT_GT(repeats_differ, 80);
  EXPECT_GT(seeds_differ, 80);
}

}  // namespace
}  // namespace travel
