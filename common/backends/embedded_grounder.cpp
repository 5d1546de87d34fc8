#include "common/backends/embedded_grounder.hpp"

#include <algorithm>

#include "common/core/error.hpp"

namespace travel {

EmbeddedGrounder::EmbeddedGrounder(std::shared_ptr<const PhraseMatcher> matcher) : matcher_(std::move(matcher)) {
  if (!matcher_) throw Error("EmbeddedGrounder: no phrase matcher given");
}

GroundingMatrix EmbeddedGrounder::ground(const Scene& scene, const std::vector<std::string>& landmarks,
                                         const std::vector<ViewpointId>& nodes) const {
  GroundingMatrix a;
  a.reserve(landmarks.size());
  const double threshold = matcher_->options().threshold;
  const bool graded = matcher_->options().graded;
  const double floor = std::min(matcher_->options().graded_floor, 0.999);
  for (const auto& matches : matcher_->match(scene, landmarks, nodes)) {
    auto& row = a.emplace_back(nodes.size(), 0.0);
    for (size_t n = 0; n < nodes.size(); ++n)
      row[n] = graded ? std::max(0.0, (matches[n].similarity - floor) / (1.0 - floor))
                      : (matches[n].similarity >= threshold ? 1.0 : 0.0);
  }
  return a;
}

}  // namespace travel
