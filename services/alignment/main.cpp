// travel-alignment: Pano2Land scores and the tie-broken choice per repeat (step 5).
#include "common/pipeline/prepare_method.hpp"
#include "common/services/stage_handlers.hpp"
#include "common/services/stage_worker.hpp"

int main(int argc, char** argv) {
  using namespace travel::services;
  return stage_worker_main(argc, argv, travel::kAlignmentService, {.landmarks = false, .retrieval = false, .grounding = false},
                           [](const StageContext& c) {
                             travel::MethodOptions method = c.config.method;
                             travel::prepare_method(method, c.world->data_root(), c.config.cache_dir);
                             return alignment_handler(method);
                           });
}
