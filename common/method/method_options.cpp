#include "common/method/method_options.hpp"

#include "common/core/error.hpp"

namespace travel {

Ranking parse_ranking(const std::string& text) {
  if (text == "alignment") return Ranking::kAlignment;
  if (text == "rating") return Ranking::kRating;
  if (text == "combined") return Ranking::kCombined;
  throw Error("ranking '" + text + "' is not known (alignment | rating | combined)");
}

std::string to_string(Ranking ranking) {
  return ranking == Ranking::kRating ? "rating" : ranking == Ranking::kCombined ? "combined" : "alignment";
}

HypothesisMode parse_hypothesis_mode(const std::string& text) {
  if (text == "top_k") return HypothesisMode::kTopK;
  if (text == "all_nodes") return HypothesisMode::kAllNodes;
  throw Error("hypotheses '" + text + "' is not known (top_k | all_nodes)");
}

std::string to_string(HypothesisMode mode) { return mode == HypothesisMode::kAllNodes ? "all_nodes" : "top_k"; }

}  // namespace travel
