#include "common/method/combined_ranking.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace travel {
namespace {

TEST(LandmarkCoverage, WorkedExample) {
  EXPECT_DOUBLE_EQ(landmark_coverage({{1, 0, 0}, {0, 0, 0.5}}), 0.75);
  // One node cannot serve two landmarks, unlike Pano2Land.
  EXPECT_DOUBLE_EQ(landmark_coverage({{1}, {1}}), 0.5);
  // Order matters.
  EXPECT_DOUBLE_EQ(landmark_coverage({{0, 1}, {1, 0}}), 0.5);
  EXPECT_DOUBLE_EQ(landmark_coverage({}), 0.0);
}

TEST(GeometricCues, TurnsAndFloors) {
  using Turn = InstructionCues::Turn;
  using Vertical = InstructionCues::Vertical;
  EXPECT_TRUE(turn_agrees(Turn::kLeft, -90));
  EXPECT_FALSE(turn_agrees(Turn::kLeft, 90));
  EXPECT_FALSE(turn_agrees(Turn::kLeft, -5));  // straight on is not a turn
  EXPECT_TRUE(turn_agrees(Turn::kRight, 45));
  EXPECT_TRUE(turn_agrees(Turn::kAround, 170));
  EXPECT_FALSE(turn_agrees(Turn::kNone, 90));
  EXPECT_TRUE(floor_agrees(Vertical::kUp, 3.2));
  EXPECT_FALSE(floor_agrees(Vertical::kUp, 0.1));
  EXPECT_TRUE(floor_agrees(Vertical::kLevel, 0.2));
  EXPECT_FALSE(floor_agrees(Vertical::kLevel, -3.0));
  EXPECT_TRUE(floor_agrees(Vertical::kUnknown, -3.0));
}

TEST(LengthPrior, CountsHopsPerInstructionLength) {
  Episode short_path, long_path, another_short;
  short_path.instruction = "Walk to the door.";  // 4 words, bin 0
  short_path.reference = {"a", "b", "c"};        // 2 hops
  another_short = short_path;
  long_path.instruction = "Walk to the door.";
  long_path.reference = {"a", "b", "c", "d", "e"};  // 4 hops
  const LengthPrior prior = LengthPrior::fit({short_path, another_short, long_path});
  EXPECT_NEAR(prior.probability(4, 2), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(prior.probability(4, 4), 1.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(prior.probability(4, 3), LengthPrior::kFloor);
  EXPECT_DOUBLE_EQ(prior.probability(40, 2), LengthPrior::kFloor);  // no episode that long
}

TEST(CombinedScores, AddsTheWeightedTerms) {
  Episode e;
  e.instruction = "Turn left to the door.";  // 5 words
  e.reference = {"a", "b"};
  const LengthPrior prior = LengthPrior::fit({e});  // P(1 hop | bin 0) = 1
  Hypothesis left{"b", 0.4, {"a", "b"}, -80.0, 0.0};
  Hypothesis right{"c", 0.9, {"a", "c", "d"}, 80.0, 0.0};
  RankingWeights w;
  w.terms = {};
  w[kGoalTerm] = 1.0, w[kAlignmentTerm] = 2.0, w[kLengthPriorTerm] = 0.5, w[kDirectionTerm] = 0.3;
  w[kFloorTerm] = 1.0, w[kPerHopTerm] = 0.1;
  const auto scores = combined_scores(path_features({left, right}), {{{0, 1}}, {{0, 0, 0}}}, read_cues(e.instruction), prior, w);
  ASSERT_EQ(scores.size(), 2u);
  // left: goal 0.4 + coverage 2 * 1 + prior 0.5 * log 1 + direction 0.3 + level floor 1.0 - 1 hop x 0.1
  EXPECT_NEAR(scores[0], 0.4 + 2.0 + 0.0 + 0.3 + 1.0 - 0.1, 1e-12);
  // right: goal 0.9 + coverage 0 + prior 0.5 * log(1e-4) + no direction + level floor 1.0 - 2 hops x 0.1
  EXPECT_NEAR(scores[1], 0.9 + 0.5 * std::log(LengthPrior::kFloor) + 1.0 - 0.2, 1e-12);
}

TEST(CombinedScores, PenultimateLandmarkAtTheGoal) {
  Episode e;
  e.instruction = "Go to the kitchen and the fridge";
  e.reference = {"a", "b"};
  const LengthPrior prior = LengthPrior::fit({e});
  const Hypothesis h{"b", 0.0, {"a", "b"}};
  RankingWeights only_penultimate;
  only_penultimate.terms = {};
  only_penultimate[kPenultimateTerm] = 2.0;
  // Rows: kitchen, fridge; the kitchen is seen at the goal with 0.5.
  const auto scores = combined_scores(path_features(std::vector<Hypothesis>{h}), {{{0, 0.5}, {0, 1}}}, read_cues(e.instruction), prior, only_penultimate);
  EXPECT_DOUBLE_EQ(scores[0], 1.0);
}

}  // namespace
}  // namespace travel
