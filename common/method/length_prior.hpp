#pragma once
// How many steps a path takes, given how many words describe it: P(hops | word-count bin),
// counted on training episodes (R2R train: 4-6 hops mostly, more for longer instructions).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/domain/episode.hpp"

namespace travel {

class LengthPrior {
 public:
  static constexpr int kWordsPerBin = 8;
  static constexpr int kBins = 8;             // the last bin holds every longer instruction
  static constexpr double kFloor = 1e-4;      // probability of a length never seen in its bin

  LengthPrior() = default;
  static LengthPrior fit(const std::vector<Episode>& training_episodes);

  double probability(int words, int hops) const;
  double log_probability(int words, int hops) const;
  bool empty() const { return counts_.empty(); }

  // A text form that parse() reads back exactly (counts are whole numbers); parse() gives
  // nullopt for text that is not one, or of other bin constants.
  std::string serialize() const;
  static std::optional<LengthPrior> parse(std::string_view text);

 private:
  static int bin(int words);
  std::vector<std::vector<double>> counts_;  // [bin][hops]
  std::vector<double> totals_;
};

}  // namespace travel
