#pragma once
// Beyond the paper: the choice among the combined ranking's few best hypotheses, by a small
// network over what the ranking does not weigh together: its score, the path's steps, its
// length in metres against the instruction's words (RerankInputs). A weighted sum over all
// hypotheses found nothing in metres per word; among the best few, the network does (how long
// a walk "down the hall and into the bedroom" is, is no straight line in the words). Of the
// `top` best-scoring hypotheses the one of the highest
//     output . tanh(hidden z + bias) + linear . z,    z = (inputs - mean) / scale
// is chosen (all_nodes hypotheses only; of method.keep_hypotheses at most, the ones lazy
// grounding finishes). travel fit-ranking fits it on the training split (ranking_fit.hpp);
// with top 0 the best-scoring hypothesis is chosen.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace travel {

// The score, the steps, log(metres) and log(metres) x log(words) (metres at least 0.5, words
// at least 1).
inline constexpr size_t kRerankInputs = 4;
using RerankInputs = std::array<double, kRerankInputs>;
RerankInputs rerank_inputs(double score, int hops, double metres, int words);

struct Reranker {
  int top = 0;
  std::vector<double> mean, scale, linear;  // one per input
  std::vector<std::vector<double>> hidden;  // one row per unit, one weight per input
  std::vector<double> bias, output;         // one per unit

  bool active() const { return top > 0; }
  // What is wrong with the shapes ("hidden row 2 has 3 weights, not 4"); empty when none.
  std::string shape_error() const;
  double score(const RerankInputs& inputs) const;
  // The index of the candidate it scores highest (the first of equals); 0 when there is none.
  size_t best(const std::vector<RerankInputs>& candidates) const;
};

// configs/local.yaml's, the built-in default: fitted on R2R train by travel fit-ranking.
Reranker fitted_reranker();

// The indices of the `top` best `scores`, best first; of equals the earlier first.
std::vector<size_t> best_scoring(const std::vector<double>& scores, size_t top);

}  // namespace travel
