#include "common/pipeline/loaded_pipeline.hpp"

#include "common/pipeline/prepare_method.hpp"

namespace travel {

namespace {

MethodOptions prepared(const Config& config, const DataRoot& root) {
  MethodOptions method = config.method;
  prepare_method(method, root, config.cache_dir);
  return method;
}

}  // namespace

LoadedPipeline::LoadedPipeline(const Config& config, StageSelection stages)
    : world_(run_data_root(config), parse_map_kind(config.map), {.cache_dir = config.cache_dir}),
      backends_(make_backends(config, stages)),
      method_(prepared(config, world_.data_root())),
      pipeline_(world_, backends_.view(), method_) {}

}  // namespace travel
