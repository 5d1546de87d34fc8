#pragma once
// What an instruction says about a path's shape, beyond its landmarks: the first turn
// ("turn left", "go right"), whether it climbs or descends stairs, and its length in words
// (longer instructions describe longer paths).
//
// Worked examples (tests/unit/instruction_cues_test.cpp):
//   "Turn left and walk down the hall."       -> first turn left, level (no stairs), 7 words
//   "Go up the stairs and stop at the top."   -> no turn, up
//   "Walk down the steps, then turn right."   -> no turn in the first clause, down
#include <string>

namespace travel {

struct InstructionCues {
  enum class Turn { kNone, kLeft, kRight, kAround };
  enum class Vertical { kUnknown, kUp, kDown, kLevel };
  Turn first_turn = Turn::kNone;
  Vertical vertical = Vertical::kUnknown;
  int words = 0;
  std::string actions;  // its turns and climbs in order (common/method/actions.hpp)
};

InstructionCues read_cues(const std::string& instruction);

}  // namespace travel
