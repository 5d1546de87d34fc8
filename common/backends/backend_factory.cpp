#include "common/backends/backend_factory.hpp"

#include <cmath>

#include "common/core/cache_file.hpp"
#include "common/core/error.hpp"
#include "common/backends/embedded_grounder.hpp"
#include "common/backends/embedded_retriever.hpp"
#include "common/backends/model_backends.hpp"
#include "common/text/landmark_extractor.hpp"
#include "common/text/lemmatizer.hpp"
#include "common/text/phrase_matcher.hpp"

namespace travel {

namespace {

// The backend kinds each stage knows; the first is the embedded one where there is one.
const std::map<std::string, std::vector<std::string>>& known_kinds() {
  static const std::map<std::string, std::vector<std::string>> kinds{{"landmarks", {"embedded", "llm"}},
                                                                    {"retrieval", {"embedded", "embedding"}},
                                                                    {"grounding", {"embedded", "vlm"}},
                                                                    {"rating", {"none", "vlm"}}};
  return kinds;
}

void require_known_kind(const BackendConfig& backend, const std::string& stage) {
  const auto& kinds = known_kinds().at(stage);
  if (std::find(kinds.begin(), kinds.end(), backend.kind) != kinds.end()) return;
  std::string list;
  for (const auto& k : kinds) list += (list.empty() ? "" : " | ") + k;
  throw Error("backends." + stage + ".kind '" + backend.kind + "' is not known (this build has: " + list + ")");
}

template <typename T>
void read_option(const BackendConfig& backend, const std::string& stage, const std::string& key, T& out) {
  if (!backend.options[key]) return;
  try {
    out = backend.options[key].as<T>();
  } catch (const YAML::Exception& e) {
    throw Error("backends." + stage + "." + key + " has the wrong type (" + e.what() + ")");
  }
}

// Options of the embedded text backends: the grounding section's threshold (read by every
// process, since retrieval's support counts sources above it too: a retrieval worker must agree
// with the in-process run), the retrieval section's support weight; one PhraseMatcher (one
// mapping of the word vectors) serves both.
EmbeddedTextOptions text_options(const Config& config, bool retrieval, bool grounding) {
  EmbeddedTextOptions options;
  options.word_vectors = config.glove.empty() ? config.cache_dir / text::kWordVectorsFile : config.glove;
  options.term_index_dir = cache_subdir(config.cache_dir, "term-index");
  if (config.grounding.kind == "embedded") {
    read_option(config.grounding, "grounding", "threshold", options.threshold);
    read_option(config.grounding, "grounding", "graded", options.graded);
    read_option(config.grounding, "grounding", "graded_floor", options.graded_floor);
  }
  if (retrieval) read_option(config.retrieval, "retrieval", "support_weight", options.support_weight);
  // What counts as observed is one choice for both stages, also in a grounding worker that has
  // no retrieval: otherwise its grounder would read the object names a run had switched off.
  if (config.retrieval.kind == "embedded") {
    read_option(config.retrieval, "retrieval", "use_captions", options.use_captions);
    read_option(config.retrieval, "retrieval", "use_objects", options.use_objects);
  }
  for (const auto* backend : {&config.grounding, &config.retrieval}) {
    const bool is_grounding = backend == &config.grounding;
    if (is_grounding ? !grounding : !retrieval) continue;
    for (const auto& kv : backend->options) {
      if (!kv.first.IsScalar())
        throw Error(std::string("backends.") + (is_grounding ? "grounding" : "retrieval") + " has a key that is not a name");
      const std::string key = kv.first.as<std::string>();
      const bool known = is_grounding ? (key == "threshold" || key == "graded" || key == "graded_floor")
                                      : (key == "support_weight" || key == "use_captions" || key == "use_objects" ||
                                         key == "pointer_prior_from" || key == "pointer_prior_weight" ||
                                         key == "pointer_anchor_weight");
      if (!known)
        throw Error(std::string("backends.") + (is_grounding ? "grounding" : "retrieval") + "." + key +
                    " is not an option of the embedded backend");
    }
  }
  return options;
}

template <typename Stage>
std::unique_ptr<Stage> keep_counters(ModelBackend<Stage> built, const std::string& stage, BackendSet& set) {
  set.model_calls[stage] = std::move(built.counters);
  return std::move(built.backend);
}

}  // namespace

nlohmann::json BackendSet::model_calls_json() const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [stage, counters] : model_calls) out[stage] = model::to_json(counters->snapshot());
  return out;
}

PointerOptions pointer_options(const Config& config) {
  PointerOptions options;
  if (config.retrieval.kind != "embedded") return options;
  std::string from;
  read_option(config.retrieval, "retrieval", "pointer_prior_from", from);
  read_option(config.retrieval, "retrieval", "pointer_prior_weight", options.prior_weight);
  read_option(config.retrieval, "retrieval", "pointer_anchor_weight", options.anchor_weight);
  if (!from.empty() && from != "reverie")
    throw Error("backends.retrieval.pointer_prior_from '" + from + "': the prior is counted on REVERIE train (reverie)");
  if (from.empty() && config.retrieval.options["pointer_prior_weight"])
    throw Error("backends.retrieval.pointer_prior_weight is set without pointer_prior_from: there is no prior to weigh");
  if (!std::isfinite(options.prior_weight)) throw Error("backends.retrieval.pointer_prior_weight is not a number");
  if (!std::isfinite(options.anchor_weight)) throw Error("backends.retrieval.pointer_anchor_weight is not a number");
  options.prior = !from.empty();
  return options;
}

EmbeddedTextOptions embedded_text_options(const Config& config) {
  return text_options(config, config.retrieval.kind == "embedded", config.grounding.kind == "embedded");
}

BackendSet make_backends(const Config& config, StageSelection which) {
  BackendSet set;
  const bool embedded_retrieval = which.retrieval && config.retrieval.kind == "embedded";
  const bool embedded_grounding = which.grounding && config.grounding.kind == "embedded";
  if (which.landmarks || embedded_retrieval || embedded_grounding)
    text::Lemmatizer::instance().keep_answers_in(cache_subdir(config.cache_dir, "lemmas"));
  if (which.landmarks) {
    require_known_kind(config.landmarks, "landmarks");
    auto embedded = std::make_unique<EmbeddedLandmarkExtractor>();
    if (config.landmarks.kind == "llm")
      set.landmarks = keep_counters(
          make_llm_landmark_extractor(config.landmarks.options, "backends.landmarks", config.cache_dir, std::move(embedded)), "landmarks", set);
    else
      set.landmarks = std::move(embedded);
  }
  if (which.retrieval) {
    require_known_kind(config.retrieval, "retrieval");
    set.rooms = std::make_unique<RoomEvidence>(cache_subdir(config.cache_dir, "rooms"));
  }
  if (which.grounding) require_known_kind(config.grounding, "grounding");
  if (embedded_retrieval || embedded_grounding) {
    const auto matcher = std::make_shared<const PhraseMatcher>(text_options(config, embedded_retrieval, embedded_grounding));
    if (embedded_retrieval) set.retriever = std::make_unique<EmbeddedRetriever>(matcher);
    if (embedded_retrieval) {
      const PointerOptions pointing = pointer_options(config);
      std::shared_ptr<const PointerPrior> prior;
      if (pointing.prior)
        prior = std::make_shared<const PointerPrior>(counted_pointer_prior(run_data_root(config), cache_subdir(config.cache_dir, "pointer-prior")));
      set.pointer = std::make_unique<ObjectPointer>(matcher, std::move(prior), pointing.prior_weight, pointing.anchor_weight);
    }
    if (embedded_grounding) set.grounder = std::make_unique<EmbeddedGrounder>(matcher);
  }
  if (which.retrieval && config.retrieval.kind == "embedding")
    set.retriever = keep_counters(make_embedding_retriever(config.retrieval.options, "backends.retrieval", config.cache_dir), "retrieval", set);
  if (which.grounding && config.grounding.kind == "vlm")
    set.grounder = keep_counters(make_vlm_grounder(config.grounding.options, "backends.grounding", config.cache_dir), "grounding", set);
  if (which.rating) {
    require_known_kind(config.rating, "rating");
    if (config.method.ranking == Ranking::kRating && config.rating.kind == "none")
      throw Error("method.ranking: rating needs a path rater: set backends.rating.kind (this build has: vlm)");
    if (config.method.ranking == Ranking::kRating && config.rating.kind == "vlm")
      set.rater = keep_counters(make_vlm_path_rater(config.rating.options, "backends.rating", config.cache_dir), "rating", set);
  }
  return set;
}

}  // namespace travel
