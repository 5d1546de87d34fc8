#include "common/run/navigator.hpp"

#include "common/pipeline/loaded_pipeline.hpp"
#include "common/run/coordinator_run.hpp"
#include "common/run/in_process_run.hpp"
#include "common/run/shared_run.hpp"

namespace travel {

namespace {

std::unique_ptr<World> graphs_of(const Config& config, const DataRoot& root) {
  return std::make_unique<World>(root, parse_map_kind(config.map),
                                 WorldOptions{.with_observations = false, .cache_dir = config.cache_dir});
}

}  // namespace

Navigator::Navigator(const Config& config, int threads)
    : root_(run_data_root(config)), graphs_(graphs_of(config, root_)), loaded_(std::make_unique<LoadedPipeline>(config)) {
  run_ = std::make_unique<SharedRun>([this, threads] { return std::make_unique<InProcessRun>(*loaded_, threads); });
}

Navigator::Navigator(const Config& config, std::string coordinator, net::CurveSecurity security)
    : root_(run_data_root(config)), graphs_(graphs_of(config, root_)) {
  run_ = std::make_unique<SharedRun>([coordinator = std::move(coordinator), security = std::move(security)] {
    return std::make_unique<CoordinatorRun>(
        coordinator, CoordinatorRunOptions{.run_id = "travel-navigate-" + default_run_id(),
                                           .evaluator_out_dir = "",
                                           .split = "",
                                           .repeated_ids = true,
                                           .security = security});
  });
}

Navigator::~Navigator() = default;

Episode Navigator::episode(const NavigationRequest& request) const {
  if (request.scan.empty() || request.scan.find('/') != std::string::npos ||
      !std::filesystem::exists(root_.connectivity(request.scan)))
    throw BadNavigation("scan", "no scan '" + request.scan + "' under " + root_.root().string());
  if (!graphs_->scene(request.scan)->full_graph().contains(request.start))
    throw BadNavigation("start", "'" + request.start + "' is not a viewpoint of scan " + request.scan);
  if (request.instruction.find_first_not_of(" \t\r\n") == std::string::npos)
    throw BadNavigation("instruction", "the instruction is empty");
  if (request.instruction.size() > kMaxInstructionBytes)
    throw BadNavigation("instruction", "the instruction is longer than " + std::to_string(kMaxInstructionBytes) + " bytes");
  Episode e;
  e.id = request.id;
  e.scan = request.scan;
  e.instruction = request.instruction;
  e.heading = request.heading;
  e.reference = {request.start};
  e.has_reference = false;
  return e;
}

nlohmann::json Navigator::navigate(const Episode& episode) const { return nlohmann::json::parse(run_->run_one(episode).line); }

}  // namespace travel
