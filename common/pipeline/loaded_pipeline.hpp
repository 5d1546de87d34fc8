#pragma once
// A config's method made ready to run in this process, once: its world, its backends, its
// options prepared from the data root (prepare_method) and the pipeline over them.
#include "common/backends/backend_factory.hpp"
#include "common/config/config.hpp"
#include "common/env/world.hpp"
#include "common/pipeline/in_process_pipeline.hpp"

namespace travel {

class LoadedPipeline {
 public:
  // Throws travel::Error naming what is missing (the data root, a backend's file, ...).
  explicit LoadedPipeline(const Config& config, StageSelection stages = {});
  LoadedPipeline(const LoadedPipeline&) = delete;
  LoadedPipeline& operator=(const LoadedPipeline&) = delete;

  const World& world() const { return world_; }
  const BackendSet& backends() const { return backends_; }
  const MethodOptions& method() const { return method_; }
  const InProcessPipeline& pipeline() const { return pipeline_; }

 private:
  World world_;
  BackendSet backends_;
  MethodOptions method_;
  InProcessPipeline pipeline_;
};

}  // namespace travel
