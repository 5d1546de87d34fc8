#pragma once
// Landmark phrases from an R2R instruction without a language model: a noun-phrase chunker over
// WordNet parts of speech. It keeps compound nouns and descriptive modifiers ("kitchen bar",
// "small hallway", "bathroom door"), drops directions, motion verbs and function words, reduces
// the head noun to its singular and returns the phrases in order of mention, consecutive
// duplicates removed. The last phrase is the goal:
//   "Walk past the couch. Stop just inside the bedroom doorway." -> {"couch", "bedroom doorway"}
#include <string>
#include <vector>

#include "common/domain/landmark_extractor.hpp"

namespace travel {

class EmbeddedLandmarkExtractor : public LandmarkExtractor {
 public:
  // Opens WordNet (text::Lemmatizer); throws travel::Error if its dictionary is missing.
  EmbeddedLandmarkExtractor();
  std::vector<std::string> extract(const std::string& instruction) const override;

  // Words kept in a phrase: the head noun and at most this many modifiers before it.
  static constexpr int kMaxModifiers = 2;
};

}  // namespace travel
