#pragma once
// Reads a Matterport3D `<scan>_connectivity.json` in one streaming pass (nlohmann's SAX
// interface), keeping only what the graph needs: each entry's image_id, included, the
// position in pose (entries 3, 7, 11 of the 4x4 matrix) and its unobstructed flags. No
// document tree is built (the flags alone are n x n values per scan).
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "common/domain/types.hpp"

namespace travel {

struct ConnectivityGraph {
  std::vector<ViewpointId> ids;  // included viewpoints, in file order
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::pair<int, int>> edges;  // indices into ids, both ends included and unobstructed
};

// Throws travel::Error naming `source`: for malformed JSON (with nlohmann's byte offset), and
// naming the entry and field for an included viewpoint without a string image_id, 16 numbers
// of pose or one unobstructed flag per viewpoint.
ConnectivityGraph parse_connectivity_json(std::string_view text, const std::string& source);

}  // namespace travel
