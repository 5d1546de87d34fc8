#include "common/env/visible_objects.hpp"

#include <algorithm>

#include "common/core/error.hpp"

namespace travel {

VisibleObjects VisibleObjects::load(const std::filesystem::path& objects_file) {
  if (!std::filesystem::exists(objects_file))
    throw Error("REVERIE is scored by where its target is visible, from " + objects_file.string() +
                ", which does not exist (see travel data check)");
  return VisibleObjects(ObservationStore::load({}, objects_file));
}

bool VisibleObjects::sees(const ViewpointId& viewpoint, int object) const {
  const NodeObservation* node = objects_.find(viewpoint);
  if (!node) return false;
  return std::any_of(node->objects.begin(), node->objects.end(),
                     [object](const ObjectSighting& o) { return o.id == object && !o.views.empty(); });
}

}  // namespace travel
