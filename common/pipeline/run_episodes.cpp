#include "common/pipeline/run_episodes.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

#include "common/pipeline/episode_meter.hpp"

namespace travel {

EpisodeResult run_metered(const InProcessPipeline& pipeline, const Episode& episode) {
  EpisodeMeter meter;  // this episode's model usage, apart from the other threads'
  EpisodeResult result = pipeline.run(episode);
  result.usage.stages = meter.usage().stages;
  return result;
}

std::vector<EpisodeResult> run_episodes(const InProcessPipeline& pipeline, const std::vector<Episode>& episodes,
                                        int threads, const ProgressFn& progress) {
  std::vector<EpisodeResult> results(episodes.size());
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min<int>(threads, static_cast<int>(episodes.size())));
  std::atomic<size_t> next{0};
  std::mutex progress_mutex;
  size_t done = 0;
  auto work = [&] {
    for (size_t i = next++; i < episodes.size(); i = next++) {
      results[i] = run_metered(pipeline, episodes[i]);
      if (progress) {
        std::lock_guard lock(progress_mutex);
        progress(++done, episodes.size());
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return results;
}

}  // namespace travel
