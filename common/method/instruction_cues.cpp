#include "common/method/instruction_cues.hpp"

#include <algorithm>
#include <cctype>
#include <initializer_list>

#include "common/method/actions.hpp"

namespace travel {

namespace {

// How far into the first clause a turn still counts as the first step.
constexpr size_t kFirstTurnWindow = 40;

bool contains_any(const std::string& text, std::initializer_list<const char*> phrases) {
  for (const char* p : phrases)
    if (text.find(p) != std::string::npos) return true;
  return false;
}

}  // namespace

InstructionCues read_cues(const std::string& instruction) {
  InstructionCues cues;
  std::string text;
  bool in_word = false;
  for (char c : instruction) {
    const bool letter = std::isalpha(static_cast<unsigned char>(c));
    if (letter && !in_word) ++cues.words;
    in_word = letter;
    text += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  const std::string first_clause = text.substr(0, std::min(text.find_first_of(".,;"), kFirstTurnWindow));
  const size_t left = first_clause.find("left"), right = first_clause.find("right"),
               around = first_clause.find("around");
  const size_t first = std::min({left, right, around});
  if (first != std::string::npos)
    cues.first_turn = first == left    ? InstructionCues::Turn::kLeft
                      : first == right ? InstructionCues::Turn::kRight
                                       : InstructionCues::Turn::kAround;
  if (contains_any(text, {"upstairs", "up the stair", "up stair", "up the steps", "up a flight", "up one flight"}))
    cues.vertical = InstructionCues::Vertical::kUp;
  else if (contains_any(text, {"downstairs", "down the stair", "down stair", "down the steps", "down a flight",
                               "down one flight"}))
    cues.vertical = InstructionCues::Vertical::kDown;
  else if (!contains_any(text, {"stair", "step"}))
    cues.vertical = InstructionCues::Vertical::kLevel;
  cues.actions = instruction_actions(instruction);
  return cues;
}

}  // namespace travel
