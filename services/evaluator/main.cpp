// travel-evaluator: scores episode results, answers each with its record and a run with its summary.
#include <memory>

#include "common/services/coordinator.hpp"
#include "common/services/evaluator.hpp"
#include "common/services/run_journal.hpp"
#include "common/services/stage_worker.hpp"

int main(int argc, char** argv) {
  using namespace travel::services;
  std::shared_ptr<Evaluator> evaluator;
  return stage_worker_main(argc, argv, kEvaluatorService, {.landmarks = false, .retrieval = false, .grounding = false},
                           [&evaluator](const StageContext& c) -> travel::net::BatchHandler {
                             evaluator = std::make_shared<Evaluator>(*c.world, c.config.method, journal_dir_of(c.config),
                                                                     travel::run_summary_fields(c.config));
                             evaluator->check_options(travel::run_options(c.config),
                                                      "travel-evaluator (config " + c.config.source.string() + ")");
                             return [evaluator](const std::vector<std::string_view>& bodies) {
                               return evaluator->handle_batch(bodies);
                             };
                           });
}
