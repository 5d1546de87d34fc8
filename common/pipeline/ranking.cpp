#include "common/pipeline/ranking.hpp"

#include <algorithm>
#include <numeric>

#include "common/core/error.hpp"
#include "common/method/pano2land.hpp"
#include "common/method/rerank.hpp"
#include "common/method/selection.hpp"

namespace travel {

namespace {

Alignment choose_best(std::vector<double> scores, const MethodOptions& options, const std::string& episode_id) {
  Alignment a;
  a.scores = std::move(scores);
  a.chosen = select_best(a.scores, options.seed, episode_id, options.repeats);
  if (a.chosen.empty()) a.chosen.assign(options.repeats, -1);
  return a;
}

}  // namespace

double ranking_score(const PathFeatures& path, const GroundingMatrix& matrix, const InstructionCues& cues,
                     const MethodOptions& options) {
  if (options.ranking != Ranking::kCombined) return pano2land_score(matrix);
  if (!options.length_prior) throw Error("combined ranking without a length prior (prepare_method was not called)");
  return combined_score(path, matrix, cues, *options.length_prior, options.weights);
}

Alignment align_hypotheses(const std::vector<GroundingMatrix>& matrices, const MethodOptions& options,
                           const std::string& episode_id) {
  std::vector<double> scores;
  for (const auto& m : matrices) scores.push_back(pano2land_score(m));
  return choose_best(std::move(scores), options, episode_id);
}

Alignment rank_hypotheses(const std::vector<PathFeatures>& paths, const std::vector<GroundingMatrix>& matrices,
                          const std::string& instruction, const MethodOptions& options,
                          const std::string& episode_id) {
  if (options.ranking != Ranking::kCombined) return align_hypotheses(matrices, options, episode_id);
  if (!options.length_prior) throw Error("combined ranking without a length prior (prepare_method was not called)");
  const InstructionCues cues = read_cues(instruction);
  Alignment a = choose_best(combined_scores(paths, matrices, cues, *options.length_prior, options.weights), options,
                            episode_id);
  // Of the keep best at most: lazy grounding finishes those (grounding_schedule.hpp).
  const Reranker& rerank = options.rerank;
  if (!options.reranking() || a.scores.empty()) return a;
  const std::vector<size_t> top =
      best_scoring(a.scores, static_cast<size_t>(std::min(rerank.top, std::max(1, options.keep_hypotheses))));
  std::vector<RerankInputs> candidates;
  for (size_t h : top) candidates.push_back(rerank_inputs(a.scores[h], paths[h].hops, paths[h].metres, cues.words));
  a.chosen.assign(static_cast<size_t>(options.repeats), static_cast<int>(top[rerank.best(candidates)]));
  return a;
}

namespace {

// Of the n hypotheses result's scores and choices rank: the `keep` best-scoring ones and every
// chosen one, in their original order (all of them when none is dropped).
std::vector<size_t> best_indices(const EpisodeResult& result, size_t n, size_t keep) {
  std::vector<size_t> kept_indices;
  if (n <= keep || result.scores.size() != n) {
    kept_indices.resize(n);
    std::iota(kept_indices.begin(), kept_indices.end(), 0);
    return kept_indices;
  }
  std::vector<char> kept(n, 0);
  for (size_t i : best_scoring(result.scores, keep)) kept[i] = 1;
  for (int c : result.chosen)
    if (c >= 0) kept[c] = 1;
  for (size_t i = 0; i < n; ++i)
    if (kept[i]) kept_indices.push_back(i);
  return kept_indices;
}

// result's scores and grounding (where it has them) narrowed to `kept` of the n ranked, and
// its choices renumbered.
void narrow_to(EpisodeResult& result, size_t n, const std::vector<size_t>& kept) {
  if (kept.size() == n) return;
  std::vector<int> new_index(n, -1);
  std::vector<GroundingMatrix> grounding;
  std::vector<double> scores;
  for (size_t k = 0; k < kept.size(); ++k) {
    new_index[kept[k]] = static_cast<int>(k);
    if (kept[k] < result.grounding.size()) grounding.push_back(std::move(result.grounding[kept[k]]));
    scores.push_back(result.scores[kept[k]]);
  }
  for (int& c : result.chosen)
    if (c >= 0) c = new_index[c];
  result.grounding = std::move(grounding);
  result.scores = std::move(scores);
}

size_t written_count(const MethodOptions& options, size_t n) {
  return options.hypotheses == HypothesisMode::kAllNodes ? static_cast<size_t>(std::max(0, options.keep_hypotheses)) : n;
}

}  // namespace

std::vector<size_t> keep_best_hypotheses(EpisodeResult& result, size_t keep) {
  const size_t n = result.hypotheses.size();
  const std::vector<size_t> kept = best_indices(result, n, keep);
  if (kept.size() == n) return kept;
  std::vector<Hypothesis> hypotheses;
  hypotheses.reserve(kept.size());
  for (size_t i : kept) hypotheses.push_back(std::move(result.hypotheses[i]));
  result.hypotheses = std::move(hypotheses);
  narrow_to(result, n, kept);
  return kept;
}

std::vector<size_t> keep_written_hypotheses(EpisodeResult& result, const MethodOptions& options) {
  return keep_best_hypotheses(result, written_count(options, result.hypotheses.size()));
}

std::vector<size_t> keep_written_hypotheses(EpisodeResult& result, const HypothesisTable& ranked,
                                            const MethodOptions& options) {
  const std::vector<size_t> kept = best_indices(result, ranked.size(), written_count(options, ranked.size()));
  result.hypotheses = ranked.hypotheses(kept);
  narrow_to(result, ranked.size(), kept);
  return kept;
}

Alignment rate_hypotheses(const Scene& scene, const PathRater& rater, const Episode& episode,
                          const std::vector<std::string>& landmarks, const std::vector<Hypothesis>& hypotheses,
                          const MethodOptions& options) {
  std::vector<double> ratings;
  for (const auto& h : hypotheses) ratings.push_back(rater.rate(scene, episode.instruction, landmarks, h.path));
  return choose_best(std::move(ratings), options, episode.id);
}

}  // namespace travel
