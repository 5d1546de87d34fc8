// travel-landmarks: the instruction's ordered landmark phrases (step 1).
#include "common/services/stage_handlers.hpp"
#include "common/services/stage_worker.hpp"

int main(int argc, char** argv) {
  using namespace travel::services;
  return stage_worker_main(argc, argv, travel::kLandmarksService, {.landmarks = true, .retrieval = false, .grounding = false},
                           [](const StageContext& c) { return landmarks_handler(*c.backends.landmarks); });
}
