#pragma once
// The pointer's geometric prior: how the object an instruction's target word names tends to look
// in the boxes of the viewpoint it is pointed from ("picture" high and flat, "rug" low and wide,
// "door" spanning rows), counted on REVERIE train. Each candidate's geometry at the viewpoint is
// cut into bins (kFeatures of them: its largest box's row, elevation, size, aspect, height,
// width and centre, whether it touches the view's edge; how many views and rows it spans there,
// their total size; how many of the scan's viewpoints see it), and the prior is
//
//   log_ratio(word, bins) = sum over features of log P(bin | the target, word) / P(bin | another object, word)
//
// naive Bayes, each word's counts shrunk towards every word's (kShrink pseudo-counts), and 0 for a
// word no target of the training split was named by. It reads no object names: counting reads the
// training episodes' target ids (their answer key, as training may) and the instructions' target
// words as the method extracts them (common/method/object_target.hpp).
// Chosen on REVERIE train with the scans split in two halves, each counted on the other
// (BENCHMARKS.md "REVERIE", the pointer's prior).
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/domain/episode.hpp"
#include "common/env/data_root.hpp"
#include "common/env/observations.hpp"

namespace travel {

class LandmarkExtractor;

class PointerPrior {
 public:
  static constexpr size_t kFeatures = 12;
  static constexpr double kShrink = 5;
  using Bins = std::array<int, kFeatures>;

  // The bins of an object seen from a viewpoint (non-empty views) that `viewpoints` of the
  // scan's viewpoints see.
  static Bins bins_of(const ObjectSighting& object, int viewpoints);
  // The word a target phrase is counted by: its last word's noun lemma ("coffee tables" -> "table").
  static std::string word_of(std::string_view target);

  void count(const std::string& word, const Bins& bins, bool is_target);
  double log_ratio(const std::string& word, const Bins& bins) const;

  // Counted at the reference's goal of each episode whose target is seen there among other
  // objects: the target's bins for it, every other object's against it; the viewpoints seeing an
  // object are counted over every viewpoint of its scan's store.
  static PointerPrior fit(const std::vector<Episode>& episodes, const LandmarkExtractor& extractor,
                          const std::map<std::string, ObservationStore>& objects_by_scan);

  std::string serialize() const;
  static std::optional<PointerPrior> parse(std::string_view text);

 private:
  struct Counts {
    double total = 0;
    std::array<std::vector<double>, kFeatures> bins;
    Counts();
  };
  struct WordCounts {
    Counts target, other;
  };
  static double probability(const Counts& counts, const Counts& all, size_t feature, int bin);

  std::map<std::string, WordCounts> words_;
  WordCounts all_;
};

// The prior counted on the REVERIE train split of `root` (its episodes and its scans' objects),
// kept in cache_dir by those files' contents (empty: not kept). Throws travel::Error naming a
// file that cannot be read.
PointerPrior counted_pointer_prior(const DataRoot& root, const std::filesystem::path& cache_dir);

}  // namespace travel
