#pragma once
// Retrieval without a vision-language model: ranks the planning map's nodes by how well the
// last landmark matches their captions and objects (PhraseMatcher), score = similarity +
// support_weight * support.
#include <memory>

#include "common/backends/backends.hpp"
#include "common/text/phrase_matcher.hpp"

namespace travel {

class EmbeddedRetriever : public Retriever {
 public:
  explicit EmbeddedRetriever(std::shared_ptr<const PhraseMatcher> matcher);

  // Best first, at most k (all nodes if k exceeds them; none for no landmarks or k <= 0); ties
  // by ascending planning-map index.
  std::vector<ScoredNode> retrieve(const Scene& scene, const std::vector<std::string>& landmarks,
                                   int k) const override;

 private:
  std::shared_ptr<const PhraseMatcher> matcher_;
};

}  // namespace travel
