#include "common/method/object_target.hpp"

#include <algorithm>
#include <cctype>
#include <set>

namespace travel {

namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string last_word(const std::string& phrase) {
  const size_t space = phrase.find_last_of(' ');
  return space == std::string::npos ? phrase : phrase.substr(space + 1);
}

// The verbs of chores (and of moving) that a REVERIE instruction asks for.
const std::set<std::string>& action_verbs() {
  static const std::set<std::string> kActions{
      "clean", "wipe", "pull", "push", "fix", "pick", "bring", "take", "remove", "dust", "turn", "sit", "open", "close",
      "fetch", "grab", "move", "wash", "polish", "straighten", "tidy", "empty", "water", "check", "touch", "put",
      "place", "get", "find", "adjust", "lift", "carry", "make", "fluff", "vacuum", "spray", "scrub", "set", "lay",
      "hang", "switch", "unplug", "plug", "rearrange", "organize", "arrange", "replace", "look", "go", "walk", "fold",
      "shut", "raise", "lower", "flip", "rotate", "spin", "sweep", "mop", "dry", "use", "light", "knock", "press"};
  return kActions;
}

// What a landmark extractor may take for a noun in "clean the sink": a word followed by a
// determiner, a particle or "and" ("pick up the", "black and white picture") is no object.
bool is_action_or_modifier(const std::string& text, const std::string& phrase, size_t at) {
  // Not "on", "that" and the like: "the cushion on the chair", "the chair that is ...".
  static const std::set<std::string> kFollowers{"the", "a", "an", "up", "me", "my", "some", "all", "it", "them",
                                                "and", "any", "both", "each", "every", "our", "your"};
  if (phrase.find(' ') != std::string::npos) return false;
  if (action_verbs().count(phrase)) return true;
  if (at == std::string::npos) return false;
  size_t next = at + phrase.size();
  while (next < text.size() && std::isalpha(static_cast<unsigned char>(text[next]))) ++next;  // "cleans", "wiped"
  while (next < text.size() && text[next] == ' ') ++next;
  size_t end = next;
  while (end < text.size() && std::isalpha(static_cast<unsigned char>(text[end]))) ++end;
  return kFollowers.count(text.substr(next, end - next)) > 0;
}

// Where the instruction's first chore verb is, as a word ("dust", "clean", "look"; not a way of
// getting there, "go", "walk", "find", nor a word more often a noun or an idiom there, "light",
// "make", "use", "press"); npos for none.
size_t first_chore_verb(const std::string& text) {
  static const std::set<std::string> kNoChores{"go", "walk", "find", "press", "make", "use", "light"};
  for (size_t i = 0; i < text.size();) {
    if (!std::isalpha(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    size_t end = i;
    while (end < text.size() && std::isalpha(static_cast<unsigned char>(text[end]))) ++end;
    const std::string word = text.substr(i, end - i);
    if (action_verbs().count(word) && !kNoChores.count(word)) return i;
    i = end;
  }
  return std::string::npos;
}

}  // namespace

bool names_a_place(std::string_view landmark) {
  static const std::set<std::string> kPlaces{
      "room",     "bedroom", "bathroom", "kitchen",  "office",  "hallway", "hall",     "corridor", "lounge",
      "foyer",    "entryway", "entrance", "lobby",   "closet",  "level",   "floor",    "staircase", "stair",
      "stairs",   "stairway", "landing",  "balcony", "porch",   "patio",   "garage",   "basement", "attic",
      "den",      "library", "gym",      "laundry", "laundryroom", "toilet", "deck",   "terrace",  "yard",
      "study",    "area",    "spa",      "sauna",   "pantry",  "nursery", "workshop", "loft",     "veranda",
      "bedroom1", "washroom", "restroom", "livingroom", "diningroom", "familyroom", "playroom", "upstairs",
      "downstairs", "house", "home",     "building", "side",    "end",      "entry",    "way"};
  const std::string phrase = lower(landmark);
  return kPlaces.count(last_word(phrase)) > 0;
}

std::string target_object(std::string_view instruction, const std::vector<std::string>& landmarks) {
  if (landmarks.empty()) return "";
  const std::string text = lower(instruction);
  // The landmarks that name objects, in order, each with where it is mentioned (npos: not found).
  std::vector<std::pair<const std::string*, size_t>> objects;
  size_t searched_from = 0;  // landmarks are in order of mention: look for each after the last
  for (const auto& landmark : landmarks) {
    const std::string phrase = lower(landmark);
    const size_t at = text.find(last_word(phrase), searched_from);
    if (at != std::string::npos) searched_from = at;
    if (!names_a_place(phrase) && !is_action_or_modifier(text, phrase, at)) objects.emplace_back(&landmark, at);
  }
  const auto first_after = [&](size_t from) -> const std::string* {
    if (from == std::string::npos) return nullptr;
    for (const auto& [landmark, at] : objects)
      if (at != std::string::npos && at > from) return landmark;
    return nullptr;
  };
  if (const std::string* after_verb = first_after(first_chore_verb(text))) return *after_verb;
  if (const std::string* after_and = first_after(text.find(" and "))) return *after_and;
  return objects.empty() ? landmarks.back() : *objects.front().first;
}

std::string target_anchor(const std::vector<std::string>& landmarks, const std::string& target) {
  const auto it = std::find(landmarks.begin(), landmarks.end(), target);
  return it == landmarks.end() || it + 1 == landmarks.end() ? std::string() : *(it + 1);
}

}  // namespace travel
