#pragma once
// Builds each stage's backend from the config's `backends` section.
#include <map>
#include <memory>
#include <string>

#include "common/config/config.hpp"
#include "common/model_client/call_counters.hpp"
#include "common/backends/backends.hpp"
#include "common/backends/object_pointer.hpp"
#include "common/backends/path_rater.hpp"
#include "common/text/phrase_matcher.hpp"

namespace travel {

struct BackendSet {
  std::unique_ptr<LandmarkExtractor> landmarks;
  std::unique_ptr<Retriever> retriever;
  std::unique_ptr<Grounder> grounder;
  std::unique_ptr<PathRater> rater;  // only for method.ranking: rating
  std::unique_ptr<RoomEvidence> rooms;  // with the retriever
  std::unique_ptr<ObjectPointer> pointer;  // with an embedded retriever, on its phrase matcher
  // What each model-server backend did, by stage ("landmarks", "grounding", ...).
  std::map<std::string, std::shared_ptr<const model::CallCounters>> model_calls;

  Backends view() const {
    return {landmarks.get(), retriever.get(), grounder.get(), rater.get(), rooms.get(), pointer.get()};
  }
  // {"grounding": {"calls": .., "cache_hits": .., ...}, ...}; empty for embedded backends only.
  nlohmann::json model_calls_json() const;
};

// Only the stages named in `which` are built (a grounding worker needs no landmark extractor).
struct StageSelection {
  bool landmarks = true, retrieval = true, grounding = true;
  bool rating = true;  // built only when method.ranking is rating
};

// Throws travel::Error naming the backend kind or option at fault.
BackendSet make_backends(const Config& config, StageSelection which = {});

// The pointer's geometric prior (backends.retrieval.pointer_prior_from: reverie, the task whose
// train split it is counted on; pointer_prior_weight, default kDefaultWeight, chosen on REVERIE
// train): none unless an embedded retriever's section names one. Throws travel::Error naming
// the option at fault.
struct PointerOptions {
  static constexpr double kDefaultWeight = 0.05;
  bool prior = false;
  double prior_weight = kDefaultWeight;
  double anchor_weight = 0;  // pointer_anchor_weight: the anchor's evidence (ObjectPointer)
};
PointerOptions pointer_options(const Config& config);

// The options the embedded retriever and grounder of `config` run with (the sections of the
// stages whose kind is embedded, defaults elsewhere); throws travel::Error naming an unknown key.
EmbeddedTextOptions embedded_text_options(const Config& config);

}  // namespace travel
