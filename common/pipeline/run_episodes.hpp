#pragma once
// Runs a pipeline over many episodes on a few threads; results come back in input order, each
// with what its model calls cost (EpisodeResult::usage, counted by an EpisodeMeter).
#include <functional>
#include <vector>

#include "common/pipeline/in_process_pipeline.hpp"

namespace travel {

// One episode, with what its model calls cost apart from other threads' (EpisodeMeter).
EpisodeResult run_metered(const InProcessPipeline& pipeline, const Episode& episode);

// `progress(done, total)` is called from worker threads, serialised.
using ProgressFn = std::function<void(size_t done, size_t total)>;

std::vector<EpisodeResult> run_episodes(const InProcessPipeline& pipeline, const std::vector<Episode>& episodes,
                                        int threads, const ProgressFn& progress = {});

}  // namespace travel
