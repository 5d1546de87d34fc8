#include "common/env/scene.hpp"

#include <string_view>
#include <vector>

#include "common/core/stable_hash.hpp"

namespace travel {

Scene::Scene(NavGraph full, std::unique_ptr<NavGraph> planning_map, ObservationStore observations)
    : full_(std::move(full)), planning_(std::move(planning_map)), observations_(std::move(observations)) {
  std::call_once(loaded_, [] {});
}

Scene::Scene(NavGraph full, std::unique_ptr<NavGraph> planning_map, std::function<ObservationStore()> load,
             std::string digest)
    : full_(std::move(full)), planning_(std::move(planning_map)), load_(std::move(load)), digest_(std::move(digest)) {
  std::call_once(digested_, [] {});
}

const ObservationStore& Scene::observations() const {
  std::call_once(loaded_, [this] { observations_ = load_(); });
  return observations_;
}

// Of observations given in memory: every one, in the graph's order.
const std::string& Scene::observations_digest() const {
  std::call_once(digested_, [this] {
    std::vector<std::string_view> parts{"observations 1"};
    for (const auto& id : full_.ids()) {
      const NodeObservation* obs = observations_.find(id);
      if (!obs) continue;
      parts.push_back(id);
      parts.push_back(obs->has_captions ? "c" : "-");
      for (const auto& sector : obs->captions)
        for (const std::string* caption : {&sector.down, &sector.middle, &sector.top}) parts.push_back(*caption);
      for (const auto& object : obs->objects) parts.push_back(object.name);
    }
    digest_ = content_hash(parts);
  });
  return digest_;
}

}  // namespace travel
