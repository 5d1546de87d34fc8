#pragma once
// An episode's result checked against its scan and scored, and the record of one that failed.
#include <string>

#include "common/domain/episode.hpp"
#include "common/domain/episode_result.hpp"
#include "common/env/scene.hpp"
#include "common/env/world.hpp"
#include "common/method/method_options.hpp"

namespace travel {

// An error record: the episode, the reason (made valid UTF-8: it may quote a model server's
// reply, and episodes.jsonl and the wire take only UTF-8), nothing else.
EpisodeResult failed_result(const Episode& episode, std::string error);

// Throws travel::Error naming the episode and viewpoint when the episode's start or reference
// is not in the scan's navigation graph.
void validate_episode(const Scene& scene, const Episode& episode);

// Metrics of every repeat's chosen path and of the hypotheses, on the full graph; a REVERIE
// episode's as REVERIE scores them (common/metrics/object_goal_metrics.hpp), by the world's
// objects of its scan (World::visible_objects) and the result's pointed_object.
void evaluate_episode(const World& world, const Scene& scene, const MethodOptions& options, EpisodeResult& result);

// One path's metrics for the episode, as evaluate_episode scores each repeat.
metrics::PathMetrics score_path(const World& world, const Scene& scene, const Episode& episode, const Path& path,
                                std::optional<int> pointed_object);

// The failed episode (failed_result) scored as the agent that never moved, as the field scores a
// missing prediction: every repeat's path is [start] (SR 0, NE the start's distance to the goal,
// TL 0), no hypothesis close. Left unscored (no metrics) when its scan or path cannot be read.
EpisodeResult failed_as_never_moved(const World& world, const MethodOptions& options, const Episode& episode,
                                    std::string error);

}  // namespace travel
