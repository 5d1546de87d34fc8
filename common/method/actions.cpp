#include "common/method/actions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_set>

#include "common/method/letter_words.hpp"

namespace travel {

namespace {

bool any_of_in(const std::vector<std::string>& words, size_t from, size_t to,
               const std::unordered_set<std::string_view>& set) {
  for (size_t k = from; k < to; ++k)
    if (set.count(words[k])) return true;
  return false;
}

bool has_word(const std::vector<std::string>& words, size_t from, size_t to, std::string_view word) {
  for (size_t k = from; k < to; ++k)
    if (words[k] == word) return true;
  return false;
}

const std::unordered_set<std::string_view> kTurnVerbs = {
    "turn", "turning", "turns", "go",   "make",     "take",    "veer",  "bear",     "head",  "hang", "hook",
    "walk", "step",    "exit",  "continue", "move", "proceed", "slight", "slightly", "hard", "sharp", "quick"};
const std::unordered_set<std::string_view> kAroundVerbs = {"turn", "turning", "turns", "spin", "come"};
const std::unordered_set<std::string_view> kStairs = {"stairs", "staircase", "steps", "stair"};

// Consecutive climbs the same way are one climb.
void push(std::string& actions, char a) {
  if ((a == 'U' || a == 'D') && !actions.empty() && actions.back() == a) return;
  actions += a;
}

size_t common_subsequence(std::string_view a, std::string_view b) {
  if (a.empty() || b.empty()) return 0;
  std::vector<size_t> previous(b.size() + 1, 0), current(b.size() + 1, 0);
  for (char x : a) {
    current[0] = 0;
    for (size_t j = 0; j < b.size(); ++j)
      current[j + 1] = x == b[j] ? previous[j] + 1 : std::max(previous[j + 1], current[j]);
    std::swap(previous, current);
  }
  return previous[b.size()];
}

std::string only(std::string_view actions, std::string_view letters) {
  std::string out;
  for (char a : actions)
    if (letters.find(a) != std::string_view::npos) out += a;
  return out;
}

}  // namespace

std::string instruction_actions(const std::string& instruction) {
  const std::vector<std::string> words = letter_words(instruction);
  std::string actions;
  for (size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    const size_t back3 = i >= 3 ? i - 3 : 0, back5 = i >= 5 ? i - 5 : 0;
    if (w == "around") {
      if (i > 0 && kAroundVerbs.count(words[i - 1])) push(actions, 'A');
    } else if (w == "left" || w == "right") {
      const bool verb_before = any_of_in(words, back3, i, kTurnVerbs);
      const bool turn_after = i + 1 < words.size() && (words[i + 1] == "turn" || words[i + 1] == "and");
      if (verb_before || turn_after) push(actions, w == "left" ? 'L' : 'R');
    } else if (w == "upstairs" || (kStairs.count(w) && has_word(words, back5, i, "up"))) {
      push(actions, 'U');
    } else if (w == "downstairs" || (kStairs.count(w) && has_word(words, back5, i, "down"))) {
      push(actions, 'D');
    }
  }
  return actions;
}

std::string path_actions(const std::vector<Eigen::Vector3d>& positions, double heading) {
  std::string actions;
  double direction = heading;
  for (size_t k = 1; k < positions.size(); ++k) {
    const Eigen::Vector3d step = positions[k] - positions[k - 1];
    if (std::abs(step.z()) > kClimbM) {
      push(actions, step.z() > 0 ? 'U' : 'D');
      continue;
    }
    const double towards = std::atan2(step.x(), step.y());
    double turn = std::remainder(towards - direction, 2 * std::numbers::pi) * 180.0 / std::numbers::pi;
    if (!std::isfinite(turn)) turn = 0.0;
    direction = towards;
    if (std::abs(turn) > kAroundDeg)
      push(actions, 'A');
    else if (turn > kTurnDeg)
      push(actions, 'R');
    else if (turn < -kTurnDeg)
      push(actions, 'L');
  }
  return actions;
}

ActionMatch match_actions(std::string_view instruction, std::string_view path) {
  ActionMatch m;
  const std::string said_turns = only(instruction, "LRA"), path_turns = only(path, "LRA");
  const std::string said_climbs = only(instruction, "UD"), path_climbs = only(path, "UD");
  m.turns_matched = static_cast<int>(common_subsequence(said_turns, path_turns));
  m.turns_extra = static_cast<int>(path_turns.size()) - m.turns_matched;
  m.climbs_matched = static_cast<int>(common_subsequence(said_climbs, path_climbs));
  m.climbs_extra = static_cast<int>(path_climbs.size()) - m.climbs_matched;
  m.last_turn_agrees = !said_turns.empty() && !path_turns.empty() && said_turns.back() == path_turns.back();
  return m;
}

}  // namespace travel
