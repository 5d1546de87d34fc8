#pragma once
// The small interfaces each TRAVEL stage's backend implements. Embedded backends (no network)
// and model-server backends plug in behind them; the stage code and the services only see
// these. Implementations must be safe to call from several threads at once.
#include <string>
#include <vector>

#include "common/core/types.hpp"
#include "common/env/scene.hpp"

namespace travel {

// Step 1: the ordered landmark phrases an instruction visits ("hallway", "kitchen bar").
class LandmarkExtractor {
 public:
  virtual ~LandmarkExtractor() = default;
  virtual std::vector<std::string> extract(const std::string& instruction) const = 0;
};

struct ScoredNode {
  ViewpointId id;
  double score = 0.0;
};

// Step 2: rank the nodes of the scene's planning map as goals for the landmarks (the paper,
// and both retrievers here, rank by the last one alone, so that the first 10 are its Table 1);
// best first, at most k, ties broken by ascending viewpoint index.
class Retriever {
 public:
  virtual ~Retriever() = default;
  virtual std::vector<ScoredNode> retrieve(const Scene& scene, const std::vector<std::string>& landmarks,
                                           int k) const = 0;
};

// Step 4: A[landmark][node], whether (or how strongly, in [0, 1]) each landmark is visible at
// each node. Binary grounders answer exactly 0 or 1.
using GroundingMatrix = std::vector<std::vector<double>>;

class Grounder {
 public:
  virtual ~Grounder() = default;
  virtual GroundingMatrix ground(const Scene& scene, const std::vector<std::string>& landmarks,
                                 const std::vector<ViewpointId>& nodes) const = 0;
};

}  // namespace travel
