#pragma once
// REVERIE's pointer: which of the objects seen from a viewpoint is the one the instruction asks
// for (its predObjId). Honest perception: the objects' names are the benchmark's answer key, so
// it reads none. A candidate is an object seen from the viewpoint (non-empty views); its views
// and 2-D boxes are geometry, which place it in the panorama's captions: each box's centre gives
// its heading sector and its view's elevation row (down, level, up), whose caption is read.
// Object ids are per scan, so one object is seen from many viewpoints, each time in another
// caption: its evidence is gathered from every node asked about (retrieval asks about the whole
// planning map), the target's similarity to the caption of each of its boxes (PhraseMatcher),
// weighted by the box's area, W over area A, and the same wherever the object is seen from.
// The choice: (W + kPrior x m) / (A + kPrior), shrunk towards m, the mean over every box, so an
// object seen in a few small boxes does not outscore one seen large and often; plus kSizeWeight
// times its area at the node (the share of a view it fills, summed over its boxes there, at most
// 1), which only breaks near-ties towards the larger box. Ties: the lower object id. The node's
// object evidence (PointedObject::score, which retrieval adds to the node's score times
// method.weights.goal_object) is its best candidate's W / A plus the same size term.
// All chosen on REVERIE train (BENCHMARKS.md "REVERIE"), RGS: at configs/reverie.yaml's stops
// before goal_object, the node's own boxes alone 13.4, every node's 14.0; with goal_object 2,
// W / A for the choice too 18.0, shrunk (kPrior 0.15) 19.1; the node evidence shrunk as well
// lost 0.5 SR. kSizeWeight (own boxes): RGS 11.3 at 0.5, 10.4 at 1, 12.6 at 0; then, with the
// chore-verb target, 13.3 at 0, 13.4 at 0.02, 12.3 at -0.02. The largest caption similarity of
// its boxes instead of their mean gave 10.5.
//
// With a geometric prior (backends.retrieval.pointer_prior_from; common/backends/pointer_prior.hpp),
// a candidate's score, for the choice and for the node's evidence, adds prior_weight times the
// prior's log ratio of the target's word and the candidate's boxes at the node. On REVERIE train,
// each half of the scans counted on the other: RGS 19.0 -> 23.0, SR 52.2 -> 54.0 (0.05; 0.03
// and 0.08 within 0.2; on the choice alone, RGS 22.6 and SR unchanged).
//
// With an anchor (the landmark the instruction names right after the target: "remove the trinket
// from the shelf"; backends.retrieval.pointer_anchor_weight), a candidate's score, for the choice
// and the node's evidence, adds anchor_weight times the anchor's evidence gathered as the
// target's is (its similarity to the captions the candidate's boxes lie in, shrunk W / A): the
// object the instruction places by the shelf is seen in captions that also show one. On REVERIE
// train, each fifth of the scans with the priors counted on the other four: SR 54.9 -> 57.4, RGS
// 24.3 -> 25.4 (weight 1; 0.6 and 1.5 within 0.4 RGS). The next landmark that is no place instead
// of the next: the same within 0.2.
//
// The oracle (PhraseMatcher options use_objects, a run's --oracle-object-names) also reads each
// candidate's name: its similarity to the target is added, counted twice (to the node's evidence
// too).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "common/domain/types.hpp"
#include "common/backends/pointer_prior.hpp"
#include "common/env/scene.hpp"
#include "common/text/phrase_matcher.hpp"

namespace travel {

struct PointedObject {
  ViewpointId node;
  int object = 0;
  double score = 0;  // the node's object evidence (method.weights.goal_object): its best candidate's W / A + size
};

class ObjectPointer {
 public:
  static constexpr double kSizeWeight = 0.02;
  static constexpr double kPrior = 0.15;  // the mean evidence's weight, in views' areas

  explicit ObjectPointer(std::shared_ptr<const PhraseMatcher> matcher, std::shared_ptr<const PointerPrior> prior = nullptr,
                         double prior_weight = 0, double anchor_weight = 0);

  // One entry per node of `nodes` that sees an object, in their order; each object's evidence is
  // gathered over all of `nodes`. `anchor`: the landmark the instruction places the target by
  // ("the picture above the lamp"), "" none.
  std::vector<PointedObject> point(const Scene& scene, const std::string& target,
                                   const std::vector<ViewpointId>& nodes, const std::string& anchor = "") const;

  // The caption row and heading sector a box lies in: view = 12 * row + heading step (30 degrees,
  // the simulator's absolute heading), the box's centre offset by its angle in the 640 x 480 view
  // of 60 degrees' vertical field; sector = heading / 45 degrees.
  static int sector_of(int view, const std::array<int, 4>& box);

 private:
  std::shared_ptr<const PhraseMatcher> matcher_;
  std::shared_ptr<const PointerPrior> prior_;
  double prior_weight_;
  double anchor_weight_;
};

}  // namespace travel
