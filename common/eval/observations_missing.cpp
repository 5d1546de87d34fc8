#include "common/eval/observations_missing.hpp"

#include <spdlog/spdlog.h>

#include "common/env/observation_coverage.hpp"
#include "common/eval/summary.hpp"

namespace travel {

namespace {

std::string observations_where(const DataRoot& root) {
  const std::string base = (root.root() / "observations").string();
  if (root.observations_overlay().empty()) return base;
  return (root.observations_overlay() / "observations").string() + " over " + base;
}

}  // namespace

ObservationsMissing find_observations_missing(const World& world, const std::set<std::string>& scans) {
  ObservationsMissing missing;
  for (const auto& scan : scans) {
    std::shared_ptr<const Scene> scene;
    try {
      scene = world.scene(scan);
    } catch (const std::exception&) {
      continue;
    }
    std::vector<std::string> gaps;
    try {
      gaps = observation_coverage(world.data_root(), scene->full_graph()).gaps();
    } catch (const std::exception& e) {
      gaps = {std::string("readable observations (") + e.what() + ")"};
    }
    if (gaps.empty()) continue;
    missing[scan] = std::move(gaps);
    spdlog::warn("{} (under {}): its episodes are grounded on what there is",
                 observations_missing_line({{scan, missing[scan]}}), observations_where(world.data_root()));
  }
  return missing;
}

}  // namespace travel
