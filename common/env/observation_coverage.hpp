#pragma once
// Which viewpoints of a scan the observation files cover: what a run lacks (captions, objects,
// or some viewpoints of either) before it quietly matches phrases against less.
#include <string>
#include <vector>

#include "common/domain/types.hpp"
#include "common/env/data_root.hpp"
#include "common/env/nav_graph.hpp"

namespace travel {

struct ObservationCoverage {
  int viewpoints = 0;  // of the navigation graph
  bool captions_file = false, objects_file = false;
  std::vector<ViewpointId> without_captions, without_objects;  // graph viewpoints the files do not name

  int with_captions() const { return captions_file ? viewpoints - static_cast<int>(without_captions.size()) : 0; }
  int with_objects() const { return objects_file ? viewpoints - static_cast<int>(without_objects.size()) : 0; }
  // What is missing, one entry per kind: "captions" (no file), "objects at 3 of 117 viewpoints";
  // empty when both files cover every viewpoint.
  std::vector<std::string> gaps() const;
};

// Reads only the files' top-level keys; throws travel::Error naming a file that is not a JSON
// object.
ObservationCoverage observation_coverage(const DataRoot& root, const NavGraph& full);

}  // namespace travel
