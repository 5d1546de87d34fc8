#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "common/domain/episode.hpp"
#include "common/method/combined_ranking.hpp"
#include "common/method/length_prior.hpp"
#include "common/method/rerank.hpp"

namespace travel {

// How the winning hypothesis is found: the paper's Approach I (Pano2Land alignment of the
// grounding matrix), Approach II (a VLM rates each whole path 1-5), or beyond the paper the
// combined ranking (common/method/combined_ranking.hpp).
enum class Ranking { kAlignment, kRating, kCombined };
Ranking parse_ranking(const std::string& text);  // "alignment" | "rating" | "combined"
std::string to_string(Ranking ranking);

// Which paths are hypotheses: the paper's one per top-k goal, or every node's shortest path.
enum class HypothesisMode { kTopK, kAllNodes };
HypothesisMode parse_hypothesis_mode(const std::string& text);  // "top_k" | "all_nodes"
std::string to_string(HypothesisMode mode);

// The defaults are those of configs/local.yaml (which documents them); configs/paper.yaml states
// what the paper does differently.
struct MethodOptions {
  int top_k = 3;        // goals retrieved for the last landmark
  int repeats = 3;      // tie-break repeats (the paper: 3)
  uint64_t seed = 0;    // seeds every tie break
  double success_ndtw = 0.87;  // the paper's "accuracy" threshold on nDTW
  Ranking ranking = Ranking::kCombined;
  HypothesisMode hypotheses = HypothesisMode::kAllNodes;
  Routes routes = Routes::kMetres;
  int max_hops = 7;          // all_nodes: goals at most this many steps away
  int keep_hypotheses = 3;   // all_nodes: hypotheses kept in the result (the best ones)
  // all_nodes: the best nodes of each middle landmark (all but the last) that further
  // hypotheses go through (common/method/waypoint_hypotheses.hpp); 0: none.
  int waypoints = 0;
  RankingWeights weights;    // combined ranking
  Reranker rerank = fitted_reranker();  // combined ranking: the choice among its best few
  // combined ranking: P(hops | words) from the training split (load_length_prior).
  std::shared_ptr<const LengthPrior> length_prior;
  // Whose training split the length prior is counted on (config method.length_prior_from:
  // r2r | reverie): REVERIE's short instructions say nothing of the route's length as R2R's do.
  Task length_prior_from = Task::kR2R;
  // Ground lazily (common/pipeline/grounding_schedule.hpp): stop grounding hypotheses that can
  // no longer matter. The choice, its tie breaks and the kept hypotheses stay the same.
  bool lazy_grounding = true;
  int lazy_round_nodes = 8;  // a lazy round grounds hypotheses best-first until this many nodes

  // Whether `rerank` chooses: it reranks the combined ranking of all_nodes hypotheses.
  bool reranking() const {
    return rerank.active() && ranking == Ranking::kCombined && hypotheses == HypothesisMode::kAllNodes;
  }
};

}  // namespace travel
