#pragma once
// What travel fit-ranking learns from: every hypothesis of each finished episode with a
// reference, as its ranking terms and its quality: R2R its nDTW against the reference (on the
// full graph); REVERIE its SPL as REVERIE scores it (the target seen from its end, times
// shortest / max(shortest, length)), where an episode none of whose hypotheses sees the target
// is left out.
#include <vector>

#include "common/domain/episode_result.hpp"
#include "common/env/world.hpp"
#include "common/method/method_options.hpp"
#include "common/method/ranking_fit.hpp"

namespace travel {

// `results` must hold every hypothesis with its whole grounding (keep_hypotheses large,
// lazy_grounding off); an episode that failed, has no reference or no hypothesis is skipped.
// Throws travel::Error when options has no length prior or a result's matrices are not one per
// hypothesis.
std::vector<RankingExample> ranking_examples(const std::vector<EpisodeResult>& results, const World& world,
                                             const MethodOptions& options);

}  // namespace travel
