#pragma once
// The values the stages pass each other: viewpoints, paths, ranked goals, grounding matrices.
#include <string>
#include <vector>

namespace travel {

using ViewpointId = std::string;
using Path = std::vector<ViewpointId>;

// A retrieved goal and its score (higher is better).
struct ScoredNode {
  ViewpointId id;
  double score = 0.0;
};

// A[landmark][node], whether (or how strongly, in [0, 1]) each landmark is visible at each node.
// Binary grounders answer exactly 0 or 1.
using GroundingMatrix = std::vector<std::vector<double>>;

}  // namespace travel
