#pragma once
// Which annotated objects each viewpoint of a scan sees, as REVERIE's evaluation counts them: an
// object listed at a viewpoint with a non-empty `views` list (one within 3 m but hidden does not
// count). This is the benchmark's answer key: only the scoring reads it.
#include <filesystem>

#include "common/env/observations.hpp"

namespace travel {

class VisibleObjects {
 public:
  // A scan's objects file (observations/objects/<scan>.json); throws travel::Error naming it
  // when it is missing or malformed.
  static VisibleObjects load(const std::filesystem::path& objects_file);
  explicit VisibleObjects(ObservationStore objects) : objects_(std::move(objects)) {}

  bool sees(const ViewpointId& viewpoint, int object) const;

 private:
  ObservationStore objects_;
};

}  // namespace travel
