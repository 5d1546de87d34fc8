#include "common/pipeline/stages.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "common/core/cache_file.hpp"
#include "common/core/error.hpp"
#include "common/core/utf8.hpp"
#include "common/domain/episode.hpp"
#include "common/method/instruction_cues.hpp"
#include "common/method/length_prior_cache.hpp"
#include "common/method/pano2land.hpp"
#include "common/method/selection.hpp"

namespace travel {

EpisodeResult failed_result(const Episode& episode, std::string error) {
  EpisodeResult result;
  result.episode = episode;
  result.error = valid_utf8(std::move(error));
  return result;
}

std::vector<ViewpointId> distinct_nodes(const std::vector<Hypothesis>& hypotheses) {
  std::vector<ViewpointId> nodes;
  std::unordered_set<ViewpointId> seen;
  for (const auto& h : hypotheses)
    for (const auto& vp : h.path)
      if (seen.insert(vp).second) nodes.push_back(vp);
  return nodes;
}

std::vector<GroundingMatrix> hypothesis_matrices(const std::vector<Hypothesis>& hypotheses,
                                                 const std::vector<ViewpointId>& nodes,
                                                 const GroundingMatrix& node_matrix) {
  std::unordered_map<ViewpointId, size_t> column;
  for (size_t j = 0; j < nodes.size(); ++j) column.emplace(nodes[j], j);
  std::vector<GroundingMatrix> out;
  out.reserve(hypotheses.size());
  for (const auto& h : hypotheses) {
    GroundingMatrix m(node_matrix.size(), std::vector<double>(h.path.size(), 0.0));
    for (size_t i = 0; i < node_matrix.size(); ++i)
      for (size_t j = 0; j < h.path.size(); ++j) {
        auto it = column.find(h.path[j]);
        if (it == column.end()) throw Error("grounding reply lacks node " + h.path[j]);
        m[i][j] = node_matrix[i].at(it->second);
      }
    out.push_back(std::move(m));
  }
  return out;
}

void prepare_method(MethodOptions& options, const DataRoot& root, const std::string& split) {
  if (options.ranking != Ranking::kCombined || options.length_prior) return;
  options.length_prior =
      std::make_shared<const LengthPrior>(fitted_length_prior(root.split(split), default_cache_dir() / "length-prior"));
}

std::vector<ViewpointId> take_retrieved_last(std::vector<ScoredNode>& ranking, const MethodOptions& options) {
  std::vector<ViewpointId> top;
  for (size_t i = 0; i < ranking.size() && i < static_cast<size_t>(kRetrievedLast); ++i) top.push_back(ranking[i].id);
  if (options.hypotheses == HypothesisMode::kTopK && ranking.size() > static_cast<size_t>(options.top_k))
    ranking.resize(static_cast<size_t>(options.top_k));
  return top;
}

HypothesisPlan plan_stage(const NavGraph& map, const ViewpointId& start, double heading,
                          const std::vector<ScoredNode>& goals, size_t landmark_count, const MethodOptions& options) {
  if (options.hypotheses == HypothesisMode::kAllNodes)
    return plan_stage(map, start, heading, node_scores(map, goals), options);
  HypothesisSet set = plan_hypotheses(map, start, goals, landmark_count);
  HypothesisPlan plan{HypothesisTable::of(set.hypotheses), std::move(set.problem), set.kept_short};
  describe_geometry(map, heading, plan.table);
  return plan;
}

HypothesisPlan plan_stage(const NavGraph& map, const ViewpointId& start, double heading,
                          const std::vector<double>& node_scores, const MethodOptions& options) {
  if (options.hypotheses != HypothesisMode::kAllNodes)
    throw Error("node scores plan every node's hypothesis (hypotheses: all_nodes), not top_k");
  HypothesisPlan plan = plan_all_hypotheses(map, start, node_scores, options.max_hops);
  describe_geometry(map, heading, plan.table);
  return plan;
}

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
  return choose_best(combined_scores(paths, matrices, read_cues(instruction), *options.length_prior, options.weights),
                     options, episode_id);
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
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return result.scores[a] > result.scores[b]; });
  std::vector<char> kept(n, 0);
  for (size_t i = 0; i < keep; ++i) kept[order[i]] = 1;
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

void validate_episode(const Scene& scene, const Episode& episode) {
  if (episode.reference.empty()) throw Error("episode " + episode.id + " has no reference path (its start)");
  for (const auto& vp : episode.reference)
    if (!scene.full_graph().contains(vp))
      throw Error("episode " + episode.id + ": viewpoint " + vp + " of its path is not in the navigation graph of scan " +
                  episode.scan);
}

namespace {

bool on_planning_map(const Scene& scene, const Path& path) {
  for (const auto& vp : path)
    if (!scene.planning_map().contains(vp)) return false;
  return true;
}

}  // namespace

void evaluate_episode(const Scene& scene, const MethodOptions& options, EpisodeResult& result) {
  const NavGraph& g = scene.full_graph();
  const Path& reference = result.episode.reference;
  result.repeat_metrics.clear();
  result.any_hypothesis_close = false;
  result.reference_on_map = true;
  if (!result.episode.has_reference) return;
  for (size_t r = 0; r < result.chosen.size(); ++r)
    result.repeat_metrics.push_back(metrics::evaluate_path(g, result.chosen_path(r), reference));
  result.any_hypothesis_close = false;
  for (const auto& h : result.hypotheses)
    if (metrics::ndtw(g, h.path, reference) > options.success_ndtw) result.any_hypothesis_close = true;
  result.reference_on_map = on_planning_map(scene, reference);
}

EpisodeResult failed_as_never_moved(const World& world, const MethodOptions& options, const Episode& episode,
                                    std::string error) {
  EpisodeResult result = failed_result(episode, std::move(error));
  try {
    const auto scene = world.scene(result.episode.scan);
    validate_episode(*scene, result.episode);
    if (!result.episode.has_reference) return result;  // nothing to score it on
    const Path never_moved{result.episode.reference.front()};
    const auto metrics = metrics::evaluate_path(scene->full_graph(), never_moved, result.episode.reference);
    result.repeat_metrics.assign(static_cast<size_t>(std::max(1, options.repeats)), metrics);
    result.any_hypothesis_close = false;
    result.reference_on_map = on_planning_map(*scene, result.episode.reference);
  } catch (const std::exception&) {
    result.repeat_metrics.clear();  // its scan or path cannot be read: nothing to score it on
  }
  return result;
}

}  // namespace travel
