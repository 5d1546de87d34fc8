// travel-paths: one shortest-path hypothesis per goal (step 3).
#include "common/services/stage_handlers.hpp"
#include "common/services/stage_worker.hpp"

int main(int argc, char** argv) {
  using namespace travel::services;
  return stage_worker_main(argc, argv, travel::kPathsService, {.landmarks = false, .retrieval = false, .grounding = false},
                           [](const StageContext& c) { return paths_handler(*c.world, c.config.method); });
}
