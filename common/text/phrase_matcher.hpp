#pragma once
// How well a landmark phrase matches what was observed at each viewpoint: the shared core of
// the embedded retriever and grounder. A viewpoint's observations are split into sources (each
// of the 24 captions, each annotated object); a source's terms are its content words, reduced
// to their noun lemma, and its adjacent word pairs ("leather chair"); object names are
// normalised ("kitchen#cabinet" -> "kitchen cabinet") and are a term of their own as well.
// similarity(landmark, term) is 1 for the identical lemma sequence and otherwise the cosine of
// their averaged GloVe vectors (0 where a side has no known word). A source scores the max over
// its terms, a viewpoint the max over its sources.
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/domain/types.hpp"
#include "common/env/scene.hpp"
#include "common/text/glove.hpp"
#include "common/text/term_index.hpp"

namespace travel {

// Settings of the embedded (no network) text backends, filled by the config loader.
struct EmbeddedTextOptions {
  // TRVLGLV1 word vectors; empty means text::default_word_vectors_path().
  std::filesystem::path word_vectors;
  // Grounding: a landmark is visible at a viewpoint whose similarity is at least this.
  double threshold = 0.6;
  // Grounding: graded cells max(0, (similarity - graded_floor) / (1 - graded_floor)) instead of
  // the binary similarity >= threshold.
  bool graded = true;
  double graded_floor = 0.6;
  // Retrieval: score = similarity + support_weight * (share of the viewpoint's sources whose
  // similarity reaches `threshold`), so a landmark seen in many captions ranks above a stray
  // mention.
  double support_weight = 1.0;
  // Which observations count.
  bool use_captions = true;
  bool use_objects = true;
  // Where scenes' term indexes are kept between processes (common/text/term_index.hpp); empty:
  // built in memory every time.
  std::filesystem::path term_index_dir;
};

// Lemmatised words of a phrase and their averaged, unit-length vector (empty if no word is known).
struct PhraseVector {
  std::string lemmas;  // "kitchen cabinet"
  std::vector<float> vector;
};

class PhraseMatcher {
 public:
  PhraseMatcher(std::shared_ptr<const text::WordVectors> vectors, EmbeddedTextOptions options);
  // Opens options.word_vectors (or the default path); throws travel::Error if it is missing.
  explicit PhraseMatcher(EmbeddedTextOptions options);

  struct NodeMatch {
    double similarity = 0.0;  // best source
    double support = 0.0;     // share of sources with similarity >= threshold, in [0, 1]
  };
  // One entry per viewpoint in `nodes` (any viewpoint of the scene; unobserved ones score 0).
  std::vector<NodeMatch> match(const Scene& scene, const std::string& landmark,
                               const std::vector<ViewpointId>& nodes) const;
  // match() of each landmark, [landmark][node], the same numbers to the bit: the few nodes of
  // a grounding request scored against all its landmarks at once.
  std::vector<std::vector<NodeMatch>> match(const Scene& scene, const std::vector<std::string>& landmarks,
                                            const std::vector<ViewpointId>& nodes) const;

  PhraseVector embed(const std::string& phrase) const;
  double similarity(const PhraseVector& a, const PhraseVector& b) const;
  double similarity(const std::string& a, const std::string& b) const { return similarity(embed(a), embed(b)); }

  const EmbeddedTextOptions& options() const { return options_; }

 private:
  struct SceneTerms;
  std::shared_ptr<const SceneTerms> terms_for(const Scene& scene) const;
  std::shared_ptr<const SceneTerms> build_terms(const Scene& scene) const;
  TermIndex index_terms(const Scene& scene) const;
  PhraseVector embed_lemmas(const std::vector<std::string>& lemmas) const;
  void score_terms(const SceneTerms& terms, const PhraseVector& query, const std::vector<int>& ids,
                   std::vector<double>& out) const;
  void score_terms(const SceneTerms& terms, const std::vector<PhraseVector>& queries, const std::vector<int>& ids,
                   std::vector<double>& out) const;
  struct NodeTerms;
  NodeTerms node_terms(const SceneTerms& terms, const std::vector<ViewpointId>& nodes) const;
  const NodeTerms& asked_terms(const Scene& scene, const SceneTerms& terms, const std::vector<ViewpointId>& nodes,
                               NodeTerms& looked_up) const;
  std::vector<NodeMatch> node_matches(const NodeTerms& asked, const double* term_similarity) const;

  std::shared_ptr<const text::WordVectors> vectors_;
  EmbeddedTextOptions options_;
  mutable std::mutex cache_mutex_;
  mutable std::unordered_map<std::string, std::shared_ptr<const SceneTerms>> cache_;  // by scan
};

}  // namespace travel
