#pragma once
// The whole TRAVEL procedure for one episode in this process: the baseline the service
// pipeline is compared against, result for result.
#include "common/backends/backends.hpp"
#include "common/domain/episode_result.hpp"
#include "common/env/world.hpp"
#include "common/method/method_options.hpp"

namespace travel {

class InProcessPipeline {
 public:
  InProcessPipeline(const World& world, Backends backends, MethodOptions options)
      : world_(world), backends_(backends), options_(options) {}

  // Never throws for a bad episode: the failure becomes result.error.
  EpisodeResult run(const Episode& episode) const;

 private:
  const World& world_;
  Backends backends_;
  MethodOptions options_;
};

}  // namespace travel
