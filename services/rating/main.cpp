// travel-rating: Approach II, a VLM rates each whole hypothesis 1-5 and the best is chosen
// (step 5 when method.ranking is rating; grounding and alignment are then not asked).
#include "common/core/error.hpp"
#include "common/services/stage_handlers.hpp"
#include "common/services/stage_worker.hpp"

int main(int argc, char** argv) {
  using namespace travel::services;
  return stage_worker_main(argc, argv, travel::kRatingService,
                           {.landmarks = false, .retrieval = false, .grounding = false, .rating = true},
                           [](const StageContext& c) -> travel::net::RequestHandler {
                             if (!c.backends.rater)
                               throw travel::Error("travel-rating needs method.ranking: rating and backends.rating");
                             return rating_handler(*c.world, *c.backends.rater, c.config.method);
                           });
}
