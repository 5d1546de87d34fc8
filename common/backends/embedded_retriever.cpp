#include "common/backends/embedded_retriever.hpp"

#include <algorithm>
#include <numeric>

#include "common/core/error.hpp"

namespace travel {

EmbeddedRetriever::EmbeddedRetriever(std::shared_ptr<const PhraseMatcher> matcher) : matcher_(std::move(matcher)) {
  if (!matcher_) throw Error("EmbeddedRetriever: no phrase matcher given");
}

std::vector<ScoredNode> EmbeddedRetriever::retrieve(const Scene& scene, const std::vector<std::string>& landmarks,
                                                    int k) const {
  if (landmarks.empty() || k <= 0) return {};
  const auto& map = scene.planning_map();
  const auto matches = matcher_->match(scene, landmarks.back(), map.ids());
  const double weight = matcher_->options().support_weight;
  std::vector<double> scores(matches.size());
  for (size_t i = 0; i < matches.size(); ++i) scores[i] = matches[i].similarity + weight * matches[i].support;

  std::vector<int> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  const size_t keep = std::min(order.size(), static_cast<size_t>(k));
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end(),
                    [&](int a, int b) { return scores[a] != scores[b] ? scores[a] > scores[b] : a < b; });
  std::vector<ScoredNode> out;
  out.reserve(keep);
  for (size_t i = 0; i < keep; ++i) out.push_back({map.id(order[i]), scores[order[i]]});
  return out;
}

}  // namespace travel
