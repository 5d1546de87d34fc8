#include "common/pipeline/scoring.hpp"

#include <algorithm>

#include "common/core/error.hpp"
#include "common/core/utf8.hpp"
#include "common/metrics/object_goal_metrics.hpp"
#include "common/metrics/path_metrics.hpp"

namespace travel {

EpisodeResult failed_result(const Episode& episode, std::string error) {
  EpisodeResult result;
  result.episode = episode;
  result.error = valid_utf8(std::move(error));
  return result;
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

metrics::PathMetrics score_path(const World& world, const Scene& scene, const Episode& episode, const Path& path,
                                std::optional<int> pointed_object) {
  if (episode.task != Task::kReverie) return metrics::evaluate_path(scene.full_graph(), path, episode.reference);
  const auto objects = world.visible_objects(episode.scan);
  const int target = episode.target_object;
  return metrics::evaluate_object_goal(
      scene.full_graph(), path, episode.reference,
      [&objects, target](const ViewpointId& vp) { return objects->sees(vp, target); }, target, pointed_object);
}

void evaluate_episode(const World& world, const Scene& scene, const MethodOptions& options, EpisodeResult& result) {
  const NavGraph& g = scene.full_graph();
  const Path& reference = result.episode.reference;
  result.repeat_metrics.clear();
  result.any_hypothesis_close = false;
  result.reference_on_map = true;
  if (!result.episode.has_reference) return;
  for (size_t r = 0; r < result.chosen.size(); ++r)
    result.repeat_metrics.push_back(
        score_path(world, scene, result.episode, result.chosen_path(r), result.pointed_object));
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
    const auto metrics = score_path(world, *scene, result.episode, never_moved, std::nullopt);
    result.repeat_metrics.assign(static_cast<size_t>(std::max(1, options.repeats)), metrics);
    result.any_hypothesis_close = false;
    result.reference_on_map = on_planning_map(*scene, result.episode.reference);
  } catch (const std::exception&) {
    result.repeat_metrics.clear();  // its scan or path cannot be read: nothing to score it on
  }
  return result;
}

}  // namespace travel
