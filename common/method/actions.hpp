#pragma once
// What an instruction tells the walker to do, and what a path does, as one alphabet of actions
// in order: L (turn left), R (turn right), A (turn around), U (climb), D (descend). The ranking
// aligns the two sequences (the longest common subsequence of each kind).
//
// Worked examples (tests/unit/actions_test.cpp):
//   "Turn around and go straight. Take a left at the wall."        -> "AL"
//   "Walk past the sofa on your left, then turn right upstairs."    -> "RU"  (a side is no turn)
//   "Go down one flight of stairs and stop on the landing."         -> "D"
// A left or right is a turn when a verb of motion ("turn", "go", "take", "veer", ...) is among
// the three words before it, or "turn" or "and" follows it; "turn around" is A; "stairs" or
// "steps" with "up" / "down" among the five words before, or "upstairs" / "downstairs", a climb.
// A path's actions: each step's heading change against the direction it came from (the first
// against the start heading) beyond kTurnDeg is a turn, beyond kAroundDeg a turn around; a step
// that rises or falls more than kClimbM is a climb (consecutive climbs count once).
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace travel {

inline constexpr double kTurnDeg = 35.0;
inline constexpr double kAroundDeg = 135.0;
inline constexpr double kClimbM = 0.4;

std::string instruction_actions(const std::string& instruction);
// `positions` are the path's nodes in order; `heading` is the simulator's start heading
// (radians, 0 facing +y, clockwise).
std::string path_actions(const std::vector<Eigen::Vector3d>& positions, double heading);

// How the path's actions follow the instruction's, each kind (turns L/R/A, climbs U/D) on its own.
struct ActionMatch {
  int turns_matched = 0, turns_extra = 0;  // extra: the path's turns not matched
  int climbs_matched = 0, climbs_extra = 0;
  bool last_turn_agrees = false;  // both have turns and the last ones are the same
};
ActionMatch match_actions(std::string_view instruction, std::string_view path);

}  // namespace travel
