#include "common/pipeline/in_process_pipeline.hpp"

#include <exception>

#include "common/core/error.hpp"
#include "common/pipeline/episode_flow.hpp"
#include "common/pipeline/ranking.hpp"
#include "common/pipeline/scoring.hpp"

namespace travel {

namespace {

void answer(EpisodeFlow& flow, const Scene& scene, const Backends& backends, const MethodOptions& options) {
  const Episode& episode = flow.episode();
  switch (flow.step()) {
    case EpisodeFlow::Step::kLandmarks: return flow.take_landmarks(backends.landmarks->extract(episode.instruction));
    case EpisodeFlow::Step::kRetrieval:
      return flow.take_retrieval(retrieve_goals(scene, *backends.retriever, backends.rooms, backends.pointer,
                                                flow.landmarks(), flow.retrieval_ask()));
    case EpisodeFlow::Step::kPaths: return flow.take_paths(plan_paths(scene.planning_map(), flow.paths_ask(), options));
    case EpisodeFlow::Step::kGrounding:
      return flow.take_grounding(backends.grounder->ground(scene, flow.landmarks(), flow.grounding_round()));
    case EpisodeFlow::Step::kRanking:
      return flow.take_ranking(rank_hypotheses(flow.schedule().paths(), flow.schedule().ranking_matrices(),
                                               episode.instruction, options, episode.id));
    case EpisodeFlow::Step::kRating:
      if (!backends.rater) throw Error("method.ranking is rating but no path rater is configured (backends.rating)");
      return flow.take_ranking(
          rate_hypotheses(scene, *backends.rater, episode, flow.landmarks(), flow.hypotheses(), options));
    case EpisodeFlow::Step::kEvaluation: return;
  }
}

}  // namespace

EpisodeResult InProcessPipeline::run(const Episode& episode) const {
  EpisodeFlow flow(episode, options_);
  try {
    const auto scene = world_.scene(episode.scan);
    validate_episode(*scene, episode);
    while (flow.step() != EpisodeFlow::Step::kEvaluation) answer(flow, *scene, backends_, options_);
  } catch (const std::exception& e) {
    flow.fail(e.what());
  }
  return evaluated_result(world_, options_, flow.take_result());
}

}  // namespace travel
