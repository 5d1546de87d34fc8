#pragma once
// REVERIE's pointer: which of the objects seen from a viewpoint is the one the instruction asks
// for (its predObjId). Honest perception: the objects' names are the benchmark's answer key, so
// it reads none. A candidate is an object seen from the viewpoint (non-empty views); its views
// and 2-D boxes are geometry, which place it in the panorama's captions: each box's centre gives
// its heading sector and its view's elevation row (down, level, up), whose caption is read. Its
// score is the target's similarity to those captions (PhraseMatcher, weighted by each box's
// area), plus kSizeWeight times its area (the share of a view it fills, summed over its boxes, at
// most 1), which only breaks near-ties towards the larger box. Ties: the lower object id.
// kSizeWeight was chosen on REVERIE train (BENCHMARKS.md "REVERIE"): RGS 11.3 at 0.5, 10.4 at 1,
// 12.6 at 0 (the caption alone); then, with the chore-verb target, 13.3 at 0, 13.4 at 0.02,
// 12.3 at -0.02. Taking the largest caption similarity of its boxes instead of their mean gave 10.5.
//
// The oracle (PhraseMatcher options use_objects, a run's --oracle-object-names) also reads each
// candidate's name: its similarity to the target is added, counted twice.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "common/domain/types.hpp"
#include "common/env/scene.hpp"
#include "common/text/phrase_matcher.hpp"

namespace travel {

struct PointedObject {
  ViewpointId node;
  int object = 0;
};

class ObjectPointer {
 public:
  static constexpr double kSizeWeight = 0.02;

  explicit ObjectPointer(std::shared_ptr<const PhraseMatcher> matcher);

  // One entry per node of `nodes` that sees an object, in their order.
  std::vector<PointedObject> point(const Scene& scene, const std::string& target,
                                   const std::vector<ViewpointId>& nodes) const;

  // The caption row and heading sector a box lies in: view = 12 * row + heading step (30 degrees,
  // the simulator's absolute heading), the box's centre offset by its angle in the 640 x 480 view
  // of 60 degrees' vertical field; sector = heading / 45 degrees.
  static int sector_of(int view, const std::array<int, 4>& box);

 private:
  std::shared_ptr<const PhraseMatcher> matcher_;
};

}  // namespace travel
