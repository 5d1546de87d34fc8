#include "common/method/actions.hpp"

#include <gtest/gtest.h>

namespace travel {
namespace {

TEST(Actions, WorkedExamplesOfInstructions) {
  EXPECT_EQ(instruction_actions("Turn around and go straight. Take a left at the wall."), "AL");
  EXPECT_EQ(instruction_actions("Walk past the sofa on your left, then turn right upstairs."), "RU");
  EXPECT_EQ(instruction_actions("Go down one flight of stairs and stop on the landing."), "D");
}

TEST(Actions, SidesAreNoTurnsAndClimbsCountOnce) {
  EXPECT_EQ(instruction_actions("Walk past the table on your right, then stop by the door."), "");
  EXPECT_EQ(instruction_actions("Go past the chairs, right and down the hall."), "R");  // "right and": a turn
  EXPECT_EQ(instruction_actions("Go up the stairs, keep going upstairs, then make a right."), "UR");
  EXPECT_EQ(instruction_actions("Turn left, turn left again and turn around."), "LLA");
  EXPECT_EQ(instruction_actions("Left turn at the lamp."), "L");
}

TEST(Actions, APathsTurnsAgainstWhereItCameFrom) {
  // Facing +y: ahead, right (+x), two steps up the stairs, right again (now facing -y), then back.
  const std::vector<Eigen::Vector3d> path = {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 1, 1},
                                             {1, 1, 2}, {1, 0, 2}, {1, 1, 2}};
  EXPECT_EQ(path_actions(path, 0.0), "RURA");
  // Facing +x from the start, the first step ahead (+y) is a left turn.
  EXPECT_EQ(path_actions({{0, 0, 0}, {0, 1, 0}}, 1.5707963267948966), "L");
  EXPECT_EQ(path_actions({{0, 0, 0}}, 0.0), "");
}

TEST(Actions, MatchCountsEachKindInOrder) {
  const ActionMatch m = match_actions("RLU", "RRLD");
  EXPECT_EQ(m.turns_matched, 2);
  EXPECT_EQ(m.turns_extra, 1);
  EXPECT_TRUE(m.last_turn_agrees);
  EXPECT_EQ(m.climbs_matched, 0);
  EXPECT_EQ(m.climbs_extra, 1);
  const ActionMatch reversed = match_actions("LR", "RL");
  EXPECT_EQ(reversed.turns_matched, 1);  // in order: only one of the two
  EXPECT_FALSE(reversed.last_turn_agrees);
  EXPECT_FALSE(match_actions("", "L").last_turn_agrees);
}

}  // namespace
}  // namespace travel
