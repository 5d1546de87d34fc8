#pragma once
// Grounding without a vision-language model: A[landmark][node] = 1 where the landmark's
// similarity to the node's captions and objects (PhraseMatcher) reaches options.threshold, or
// with options.graded the similarity above options.graded_floor, rescaled to [0, 1].
#include <memory>

#include "common/backends/backends.hpp"
#include "common/text/phrase_matcher.hpp"

namespace travel {

class EmbeddedGrounder : public Grounder {
 public:
  explicit EmbeddedGrounder(std::shared_ptr<const PhraseMatcher> matcher);

  // landmarks.size() rows of nodes.size() entries in [0, 1] (exactly 0 or 1 unless graded).
  GroundingMatrix ground(const Scene& scene, const std::vector<std::string>& landmarks,
                         const std::vector<ViewpointId>& nodes) const override;

 private:
  std::shared_ptr<const PhraseMatcher> matcher_;
};

}  // namespace travel
