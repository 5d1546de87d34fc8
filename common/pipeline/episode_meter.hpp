#pragma once
// How an episode's EpisodeUsage (common/domain/episode_usage.hpp) is recorded: whoever runs an
// episode opens an EpisodeMeter on its thread for the episode's length. The meter is the thread's UsageSink (call_counters.hpp): every count the
// model client, the reply cache and the model backends make on that thread, and on the
// threads parallel_for starts from it, lands there as well as in the backend's run-wide
// counters, under the stage of the backend that made it. Episodes running on other threads
// have their own meters, so nothing is shared, and neither the backend interfaces nor the
// stage functions carry an accounting argument.
#include "common/domain/episode_usage.hpp"
#include "common/model_client/call_counters.hpp"

namespace travel {

// Counts what the model calls made on this thread cost while alive (see above).
class EpisodeMeter {
 public:
  EpisodeMeter() : scope_(&sink_) {}
  EpisodeMeter(const EpisodeMeter&) = delete;
  EpisodeMeter& operator=(const EpisodeMeter&) = delete;

  EpisodeUsage usage() const { return {sink_.snapshot()}; }

 private:
  model::UsageSink sink_;
  model::UsageScope scope_;
};

}  // namespace travel
