#include "common/pipeline/in_process_pipeline.hpp"

#include <exception>

#include "common/core/error.hpp"
#include "common/pipeline/grounding_schedule.hpp"

namespace travel {

EpisodeResult InProcessPipeline::run(const Episode& episode) const {
  EpisodeResult result;
  result.episode = episode;
  try {
    const auto scene = world_.scene(episode.scan);
    validate_episode(*scene, episode);
    result.landmarks = backends_.landmarks->extract(episode.instruction);
    result.goals = backends_.retriever->retrieve(*scene, result.landmarks, retrieval_k(options_));
    result.retrieved_last = take_retrieved_last(result.goals, options_);
    HypothesisPlan plan = plan_stage(scene->planning_map(), episode.reference.front(), episode.heading,
                                     result.goals, result.landmarks.size(), options_);
    if (result.goals.size() > static_cast<size_t>(options_.top_k)) result.goals.resize(options_.top_k);
    result.note = plan.problem;
    if (plan.kept_short) result.note = kKeptShortNote;
    if (options_.ranking == Ranking::kRating) {
      if (!backends_.rater) throw Error("method.ranking is rating but no path rater is configured (backends.rating)");
      result.hypotheses = plan.table.hypotheses();
      Alignment alignment =
          rate_hypotheses(*scene, *backends_.rater, episode, result.landmarks, result.hypotheses, options_);
      result.scores = std::move(alignment.scores);
      result.chosen = std::move(alignment.chosen);
      keep_written_hypotheses(result, options_);
    } else {
      GroundingSchedule schedule(std::move(plan.table), result.landmarks.size(), episode.instruction, options_);
      for (auto round = schedule.next_round(); !round.empty(); round = schedule.next_round())
        schedule.record(round, backends_.grounder->ground(*scene, result.landmarks, round));
      result.count_grounding(schedule.grounded().size(), schedule.hypotheses().path_nodes.size());
      Alignment alignment =
          rank_hypotheses(schedule.paths(), schedule.ranking_matrices(), episode.instruction, options_, episode.id);
      result.scores = std::move(alignment.scores);
      result.chosen = std::move(alignment.chosen);
      result.grounding = schedule.result_matrices(keep_written_hypotheses(result, schedule.hypotheses(), options_));
    }
    evaluate_episode(*scene, options_, result);
  } catch (const std::exception& e) {
    return failed_as_never_moved(world_, options_, episode, e.what());
  }
  return result;
}

}  // namespace travel
