#include "common/method/room_cues.hpp"

#include <algorithm>
#include <set>
#include <vector>

#include "common/core/error.hpp"
#include "common/method/letter_words.hpp"

namespace travel {

namespace {

using Words = std::vector<std::string>;

struct Phrase {
  size_t kind;
  Words words;
};

// Spellings of `phrase`: a '+' joins two words with or without a space ("bed+room" -> "bed
// room", "bedroom"); `plural` adds the last word's plural.
void add(std::vector<Phrase>& out, size_t kind, const std::string& phrase, bool plural) {
  std::vector<std::string> spellings{""};
  for (char c : phrase) {
    if (c != '+') {
      for (auto& s : spellings) s += c;
      continue;
    }
    const size_t n = spellings.size();
    for (size_t i = 0; i < n; ++i) {
      spellings.push_back(spellings[i]);
      spellings[i] += ' ';
    }
  }
  for (const auto& s : spellings) {
    out.push_back({kind, letter_words(s)});
    if (plural) out.push_back({kind, letter_words(s + "s")});
  }
}

// kind: {singular phrases that also have a plural, phrases without one}
struct KindWords {
  std::string_view kind;
  std::vector<std::string> plural, single;
};

// What instructions call each room.
const std::vector<KindWords>& instruction_words() {
  static const std::vector<KindWords> words{
      {"bedroom", {"bed+room", "guest+room"}, {"master suite", "nursery"}},
      {"bathroom", {"bath+room", "rest+room", "wash+room", "toilet room", "powder room"}, {"lavatory", "half bath"}},
      {"kitchen", {"kitchen"}, {"kitchenette"}},
      {"living",
       {"living+room", "sitting room", "family room", "tv room", "television room", "great room"},
       {"lounge", "den"}},
      {"dining", {"dining+room", "dinning+room"}, {"dining area"}},
      {"hallway", {"hallway", "hall", "corridor"}, {}},
      {"office", {"office"}, {"study"}},
      {"laundry", {"laundry room", "utility room"}, {"laundry"}},
      {"closet", {"closet"}, {}},
      {"foyer", {}, {"foyer", "entry+way", "entrance+way", "lobby"}},
      {"garage", {"garage"}, {}},
      {"outdoor", {}, {"patio", "porch", "deck", "terrace"}},
      {"balcony", {}, {"balcony"}},
      {"gym", {"exercise room", "fitness room", "workout room"}, {"gym"}},
  };
  return words;
}

// What captions call each room, or an object typical of it.
const std::vector<KindWords>& caption_words() {
  static const std::vector<KindWords> words{
      {"bedroom", {"bedroom", "bed"}, {}},
      {"bathroom", {"bathroom", "restroom", "toilet", "shower", "bathtub"}, {"tub"}},
      {"kitchen", {"kitchen", "stove", "refrigerator"}, {"fridge", "oven"}},
      {"living", {"living room", "sofa"}, {"lounge", "family room", "couch", "couches"}},
      {"dining", {"dining room"}, {"dining table"}},
      {"hallway", {"hallway", "corridor"}, {"hall"}},
      {"office", {"office", "desk", "computer"}, {}},
      {"laundry", {"washing machine"}, {"laundry", "washer", "dryer"}},
      {"closet", {"closet"}, {}},
      {"foyer", {}, {"foyer", "entryway", "lobby"}},
      {"garage", {"garage"}, {}},
      {"outdoor", {}, {"patio", "porch", "deck"}},
      {"balcony", {}, {"balcony"}},
      {"gym", {"treadmill"}, {"gym", "fitness", "exercise", "exercise equipment"}},
  };
  return words;
}

std::vector<Phrase> phrases_of(const std::vector<KindWords>& table) {
  std::vector<Phrase> out;
  for (const auto& k : table) {
    const size_t kind = room_kind_index(k.kind);
    for (const auto& p : k.plural) add(out, kind, p, true);
    for (const auto& p : k.single) add(out, kind, p, false);
  }
  return out;
}

// The longest phrase starting at words[at], or nullptr.
const Phrase* longest_at(const std::vector<Phrase>& phrases, const Words& words, size_t at) {
  const Phrase* best = nullptr;
  for (const auto& p : phrases) {
    if (at + p.words.size() > words.size() || (best && p.words.size() <= best->words.size())) continue;
    if (std::equal(p.words.begin(), p.words.end(), words.begin() + static_cast<std::ptrdiff_t>(at))) best = &p;
  }
  return best;
}

struct Mention {
  size_t kind, begin, end;  // words [begin, end)
};

std::vector<Mention> mentions(const std::vector<Phrase>& phrases, const Words& words) {
  std::vector<Mention> out;
  for (size_t at = 0; at < words.size();) {
    if (const Phrase* p = longest_at(phrases, words, at)) {
      out.push_back({p->kind, at, at + p->words.size()});
      at += p->words.size();
    } else {
      ++at;
    }
  }
  return out;
}

std::vector<std::string_view> sentences_of(std::string_view text) {
  std::vector<std::string_view> out;
  size_t begin = 0;
  for (size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size() && std::string_view(".!?;").find(text[i]) == std::string_view::npos) continue;
    const auto sentence = text.substr(begin, i - begin);
    if (sentence.find_first_not_of(" \t\r\n") != std::string_view::npos) out.push_back(sentence);
    begin = i + 1;
  }
  return out;
}

size_t whitespace_words(std::string_view text) {
  size_t n = 0;
  bool in_word = false;
  for (char c : text) {
    const bool space = std::isspace(static_cast<unsigned char>(c)) != 0;
    if (!space && !in_word) ++n;
    in_word = !space;
  }
  return n;
}

}  // namespace

const std::array<std::string_view, kRoomKinds>& room_kinds() {
  static const std::array<std::string_view, kRoomKinds> kinds{"bedroom", "bathroom", "kitchen", "living",  "dining",
                                                              "hallway", "office",   "laundry", "closet",  "foyer",
                                                              "garage",  "outdoor",  "balcony", "gym"};
  return kinds;
}

size_t room_kind_index(std::string_view kind) {
  const auto& kinds = room_kinds();
  const auto it = std::find(kinds.begin(), kinds.end(), kind);
  if (it == kinds.end()) throw Error("room kind '" + std::string(kind.substr(0, 40)) + "' is not one of the " +
                                     std::to_string(kRoomKinds) + " known (bedroom, bathroom, kitchen, ...)");
  return static_cast<size_t>(it - kinds.begin());
}

std::string goal_room(std::string_view instruction) {
  static const std::vector<Phrase> phrases = phrases_of(instruction_words());
  static const std::set<std::string> not_entered{"exit",    "exits", "exiting", "leave", "leaves",   "leaving",
                                                 "out",     "outside", "past",  "front", "through",  "toward",
                                                 "towards", "door",  "doorway", "entrance", "entry", "edge"};
  static const std::set<std::string> door{"door", "doors", "doorway", "doorways", "entrance", "entry", "threshold"};
  const auto sentences = sentences_of(instruction);
  if (sentences.empty()) return "";
  Words words = letter_words(sentences.back());
  auto found = mentions(phrases, words);
  if (found.empty() && whitespace_words(sentences.back()) <= 5 && sentences.size() > 1) {
    words = letter_words(sentences[sentences.size() - 2]);  // "... enter the bathroom. Stop there."
    found = mentions(phrases, words);
  }
  for (auto m = found.rbegin(); m != found.rend(); ++m) {
    if (m->end < words.size() && door.count(words[m->end])) continue;
    bool left = false;
    for (size_t i = m->begin >= 4 ? m->begin - 4 : 0; i < m->begin; ++i) left = left || not_entered.count(words[i]);
    if (!left) return std::string(room_kinds()[m->kind]);
  }
  return "";
}

RoomCounts room_counts(const NodeObservation& observation) {
  static const std::vector<Phrase> phrases = phrases_of(caption_words());
  RoomCounts counts{};
  if (!observation.has_captions) return counts;
  for (const auto& sector : observation.captions)
    for (const std::string* caption : {&sector.down, &sector.middle, &sector.top}) {
      const Words words = letter_words(*caption);
      std::array<bool, kRoomKinds> named{};
      for (size_t at = 0; at < words.size(); ++at)
        for (const auto& p : phrases)
          if (!named[p.kind] && at + p.words.size() <= words.size() &&
              std::equal(p.words.begin(), p.words.end(), words.begin() + static_cast<std::ptrdiff_t>(at)))
            named[p.kind] = true;
      for (size_t kind = 0; kind < kRoomKinds; ++kind) counts[kind] += named[kind] ? 1 : 0;
    }
  return counts;
}

}  // namespace travel
