#pragma once
// What travel fit-ranking learns from: every hypothesis of each finished episode with a
// reference, as its ranking terms and its nDTW against the reference (on the full graph).
#include <vector>

#include "common/env/world.hpp"
#include "common/method/method_options.hpp"
#include "common/method/ranking_fit.hpp"
#include "common/pipeline/episode_result.hpp"

namespace travel {

// `results` must hold every hypothesis with its whole grounding (keep_hypotheses large,
// lazy_grounding off); an episode that failed, has no reference or no hypothesis is skipped.
// Throws travel::Error when options has no length prior or a result's matrices are not one per
// hypothesis.
std::vector<RankingExample> ranking_examples(const std::vector<EpisodeResult>& results, const World& world,
                                             const MethodOptions& options);

}  // namespace travel
