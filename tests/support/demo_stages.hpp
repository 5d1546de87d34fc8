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

#ifndef TRAVEL_SOURCE_DIR
#error "TRAVEL_SOURCE_DIR must name the source tree"
#endif

namespace travel::testing {

inline std::filesystem::path demo_root() { return std::filesystem::path(TRAVEL_SOURCE_DIR) / "data" / "demo"; }
// Why a test of the demo world cannot run here ("" when it can), for GTEST_SKIP.
inline std::string demo_world_missing() {
  if (std::filesystem::exists(demo_root())) return "";
  return "no demo world at " + demo_root().string() + " (python3 tools/demo_world/make_demo_world.py data/demo)";
}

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
