#pragma once
// The bundled demo world (data/demo) with local.yaml's embedded backends and its method
// prepared: what the stage handlers and the evaluator run on, for tests that drive them
// without processes. Skip with demo_world_missing() first.
#include <filesystem>
#include <string>

#include "common/config/config.hpp"
#include "common/env/world.hpp"
#include "common/pipeline/prepare_method.hpp"
#include "common/backends/backend_factory.hpp"
#include "tests/support/demo_world.hpp"

namespace travel::testing {

struct DemoStages {
  DemoStages()
      : config(demo_config()),
        world(DataRoot(demo_root()), MapKind::kConnectivity),
        backends(make_backends(config, {.landmarks = true, .retrieval = true, .grounding = true, .rating = false})),
        method(config.method) {
    prepare_method(method, world.data_root(), config.cache_dir);
  }

  Config config;
  World world;
  BackendSet backends;
  MethodOptions method;

 private:
  static Config demo_config() {
    Config c = load_config(std::filesystem::path(TRAVEL_SOURCE_DIR) / "configs" / "local.yaml");
    c.data_root = demo_root();
    return c;
  }
};

}  // namespace travel::testing
