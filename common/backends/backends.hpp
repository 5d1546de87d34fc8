#pragma once
// The small interfaces each TRAVEL stage's backend implements. Embedded backends (no network)
// and model-server backends plug in behind them; the stage code and the services only see
// these. Implementations must be safe to call from several threads at once.
#include <string>
#include <vector>

#include "common/domain/landmark_extractor.hpp"
#include "common/domain/types.hpp"
#include "common/backends/path_rater.hpp"
#include "common/env/scene.hpp"
#include "common/method/room_evidence.hpp"

namespace travel {

class ObjectPointer;  // common/backends/object_pointer.hpp

// Step 2: rank the nodes of the scene's planning map as goals for the landmarks (the paper,
// and both retrievers here, rank by the last one alone, so that the first 10 are its Table 1);
// best first, at most k, ties broken by ascending viewpoint index.
class Retriever {
 public:
  virtual ~Retriever() = default;
  virtual std::vector<ScoredNode> retrieve(const Scene& scene, const std::vector<std::string>& landmarks,
                                           int k) const = 0;
};

// Step 4: the grounding matrix (common/domain/types.hpp) of the landmarks at the nodes.
class Grounder {
 public:
  virtual ~Grounder() = default;
  virtual GroundingMatrix ground(const Scene& scene, const std::vector<std::string>& landmarks,
                                 const std::vector<ViewpointId>& nodes) const = 0;
};

// One backend per stage, not owned (BackendSet owns them).
struct Backends {
  const LandmarkExtractor* landmarks = nullptr;
  const Retriever* retriever = nullptr;
  const Grounder* grounder = nullptr;
  const PathRater* rater = nullptr;  // needed for method.ranking: rating only
  const RoomEvidence* rooms = nullptr;  // with the retriever: the goal-room term of node scores
  const ObjectPointer* pointer = nullptr;  // with an embedded retriever: REVERIE's object pointer
};

}  // namespace travel
