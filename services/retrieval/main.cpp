// travel-retrieval: the top-k goal nodes for the landmarks (step 2).
#include "common/services/stage_handlers.hpp"
#include "common/services/stage_worker.hpp"

int main(int argc, char** argv) {
  using namespace travel::services;
  return stage_worker_main(argc, argv, travel::kRetrievalService, {.landmarks = false, .retrieval = true, .grounding = false},
                           [](const StageContext& c) { return retrieval_handler(*c.world, *c.backends.retriever, *c.backends.rooms,
                                                                      c.backends.pointer.get());
                           });
}
