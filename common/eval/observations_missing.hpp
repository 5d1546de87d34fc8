#pragma once
// What a run's scans lack of their observations, said once per scan in the log and kept for
// summary.json (`observations_missing`), so that a run on half the data never reads as whole.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/env/world.hpp"

namespace travel {

using ObservationsMissing = std::map<std::string, std::vector<std::string>>;

// Scans whose connectivity cannot be read are left to the episodes' own errors; an unreadable
// observation file is listed as such.
ObservationsMissing find_observations_missing(const World& world, const std::set<std::string>& scans);

}  // namespace travel
