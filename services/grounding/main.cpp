// travel-grounding: landmark x node grounding cells, a batch per request (step 4).
#include "common/services/stage_handlers.hpp"
#include "common/services/stage_worker.hpp"

int main(int argc, char** argv) {
  using namespace travel::services;
  return stage_worker_main(argc, argv, travel::kGroundingService, {.landmarks = false, .retrieval = false, .grounding = true},
                           [](const StageContext& c) { return grounding_handler(*c.world, *c.backends.grounder); });
}
