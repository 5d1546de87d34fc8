#include "common/pipeline/ranking_examples.hpp"

#include "common/core/error.hpp"
#include "common/metrics/path_metrics.hpp"
#include "common/pipeline/scoring.hpp"

namespace travel {

std::vector<RankingExample> ranking_examples(const std::vector<EpisodeResult>& results, const World& world,
                                             const MethodOptions& options) {
  if (!options.length_prior) throw Error("ranking examples without a length prior (prepare_method was not called)");
  std::vector<RankingExample> examples;
  for (const EpisodeResult& r : results) {
    if (!r.ok() || r.episode.reference.empty() || r.hypotheses.empty()) continue;
    if (r.grounding.size() != r.hypotheses.size())
      throw Error("episode " + r.episode.id + ": " + std::to_string(r.grounding.size()) + " grounding matrices for " +
                  std::to_string(r.hypotheses.size()) + " hypotheses (fit with lazy_grounding off)");
    const auto scene = world.scene(r.episode.scan);
    const NavGraph& graph = scene->full_graph();
    const bool object_goal = r.episode.task == Task::kReverie;
    const InstructionCues cues = read_cues(r.episode.instruction);
    RankingExample& e = examples.emplace_back();
    e.scan = r.episode.scan;
    e.terms.resize(static_cast<Eigen::Index>(r.hypotheses.size()), kRankingTermCount);
    e.ndtw.resize(static_cast<Eigen::Index>(r.hypotheses.size()));
    e.steps_and_metres.resize(static_cast<Eigen::Index>(r.hypotheses.size()), 2);
    e.words = cues.words;
    for (size_t h = 0; h < r.hypotheses.size(); ++h) {
      const PathFeatures path = path_features(r.hypotheses[h]);
      const RankingTerms t = ranking_terms(path, r.grounding[h], cues, *options.length_prior);
      e.steps_and_metres.row(static_cast<Eigen::Index>(h)) << path.hops, path.metres;
      for (size_t k = 0; k < kRankingTermCount; ++k) e.terms(static_cast<Eigen::Index>(h), static_cast<Eigen::Index>(k)) = t[k];
      e.ndtw[static_cast<Eigen::Index>(h)] =
          object_goal ? score_path(world, *scene, r.episode, r.hypotheses[h].path, std::nullopt).spl
                      : metrics::ndtw(graph, r.hypotheses[h].path, r.episode.reference);
    }
    // No hypothesis of a REVERIE episode sees its target: nothing to prefer, nothing to learn.
    if (object_goal && e.ndtw.maxCoeff() <= 0) examples.pop_back();
  }
  return examples;
}

}  // namespace travel
