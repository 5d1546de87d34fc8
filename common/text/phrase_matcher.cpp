#include "common/text/phrase_matcher.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <string_view>
#include <unordered_map>

#include "common/core/cache_file.hpp"
#include "common/core/error.hpp"
#include "common/text/lemmatizer.hpp"
#include "common/text/term_blocks.hpp"
#include "common/text/term_index.hpp"
#include "common/text/tokenizer.hpp"

namespace travel {

namespace {

std::vector<std::string> content_lemmas(const std::string& text) {
  auto& lemmatizer = text::Lemmatizer::instance();
  std::vector<std::string> out;
  for (const auto& w : text::words(text))
    if (!text::is_stop_word(w)) out.push_back(lemmatizer.noun_lemma(w));
  return out;
}

std::string join(const std::vector<std::string>& words, size_t from, size_t to) {
  std::string s;
  for (size_t i = from; i < to; ++i) s += (s.empty() ? "" : " ") + words[i];
  return s;
}

constexpr size_t kLanes = 8;  // terms scored together

using v4d = double __attribute__((vector_size(32)));
using v4f = float __attribute__((vector_size(16)));

// The dot products of `query` with the kLanes terms of one block (dimension-major, see
// SceneTerms::blocks), each summed in double in dimension order: lane k computes exactly what
// similarity() computes for term k, four lanes per instruction where the CPU has AVX2.
__attribute__((target_clones("avx2", "default"))) void dot_block(const float* query, const float* block, size_t dim,
                                                                   double* out) {
  v4d low = {0, 0, 0, 0}, high = {0, 0, 0, 0};
  for (size_t d = 0; d < dim; ++d) {
    v4f lanes_low, lanes_high;
    std::memcpy(&lanes_low, block + d * kLanes, sizeof lanes_low);
    std::memcpy(&lanes_high, block + d * kLanes + 4, sizeof lanes_high);
    const double a = query[d];
    low += a * __builtin_convertvector(lanes_low, v4d);
    high += a * __builtin_convertvector(lanes_high, v4d);
  }
  for (size_t k = 0; k < 4; ++k) {
    out[k] = low[k];
    out[4 + k] = high[k];
  }
}

constexpr size_t kQueryLanes = 4;  // landmarks scored together
constexpr size_t kTermsAtOnce = 4;

// The dot products of a chunk of kQueryLanes queries (dimension-major, in double) with
// kTermsAtOnce terms, each term read from its lane of a block: out[k * kQueryLanes + l] is
// query l with term k, summed in double in dimension order, the products those of dot_block
// (so the same bits). Four terms at a time keep four independent sums in flight.
__attribute__((target_clones("avx2", "default"))) void dot_terms(const double* queries, const float* const* terms,
                                                                   size_t dim, double* out) {
  v4d sum0 = {0, 0, 0, 0}, sum1 = {0, 0, 0, 0}, sum2 = {0, 0, 0, 0}, sum3 = {0, 0, 0, 0};
  for (size_t d = 0; d < dim; ++d) {
    v4d q;
    std::memcpy(&q, queries + d * kQueryLanes, sizeof q);
    const size_t at = d * kLanes;
    sum0 += q * static_cast<double>(terms[0][at]);
    sum1 += q * static_cast<double>(terms[1][at]);
    sum2 += q * static_cast<double>(terms[2][at]);
    sum3 += q * static_cast<double>(terms[3][at]);
  }
  for (size_t l = 0; l < kQueryLanes; ++l) {
    out[l] = sum0[l];
    out[kQueryLanes + l] = sum1[l];
    out[2 * kQueryLanes + l] = sum2[l];
    out[3 * kQueryLanes + l] = sum3[l];
  }
}

// similarity() where it needs no dot product: no words on a side, the same lemmas, or no
// known word on a side; nullopt where it is the vectors' cosine.
std::optional<double> similarity_without_dot(const std::string& a_lemmas, bool a_has_vector, const std::string& b_lemmas,
                                             bool b_has_vector) {
  if (a_lemmas.empty() || b_lemmas.empty()) return 0.0;
  if (a_lemmas == b_lemmas) return 1.0;
  if (!a_has_vector || !b_has_vector) return 0.0;
  return std::nullopt;
}

}  // namespace

// The terms the asked nodes' sources use, each once, and per asked node its sources (null
// where the node has none).
struct PhraseMatcher::NodeTerms {
  std::vector<const std::vector<std::vector<int>>*> sources;
  std::vector<int> needed;
};

// Every distinct term of a scene once, and per viewpoint its sources as lists of term ids.
struct PhraseMatcher::SceneTerms {
  // Terms with the same lemmas share a lemma class, so scoring compares ints, not strings.
  static constexpr int kNoLemmas = -1;       // the class of empty lemmas
  static constexpr int kUnknownLemmas = -2;  // the class of lemmas no term has
  struct Term {
    std::string lemmas;
    bool has_vector = false;
    int lemma_class = kNoLemmas;
  };
  std::vector<ViewpointId> ids;  // the full graph's, to tell a stale cache entry
  std::vector<Term> terms;
  std::unordered_map<std::string_view, int> lemma_classes;  // viewing terms' lemmas
  // Sets every term's lemma_class; once, after `terms` is complete.
  void classify_lemmas() {
    for (auto& term : terms) {
      if (term.lemmas.empty()) continue;
      term.lemma_class = lemma_classes.emplace(term.lemmas, static_cast<int>(lemma_classes.size())).first->second;
    }
  }
  int lemma_class(const std::string& lemmas) const {
    if (lemmas.empty()) return kNoLemmas;
    const auto it = lemma_classes.find(lemmas);
    return it == lemma_classes.end() ? kUnknownLemmas : it->second;
  }
  // similarity_without_dot(query, term) for a query of class `query_class`.
  static std::optional<double> known_similarity(int query_class, bool query_has_vector, const Term& term) {
    if (query_class == kNoLemmas || term.lemma_class == kNoLemmas) return 0.0;
    if (query_class == term.lemma_class) return 1.0;
    if (!query_has_vector || !term.has_vector) return 0.0;
    return std::nullopt;
  }
  // The terms' unit vectors, kLanes terms to a block, each block dimension-major:
  // blocks[(b * dim + d) * kLanes + k] is dimension d of term b * kLanes + k (0 without a vector).
  TermBlocks blocks{TermBlocks::Shape{}};  // and each term's has_vector, built or mapped (term_blocks.hpp)
  std::unordered_map<ViewpointId, std::vector<std::vector<int>>> sources;
  NodeTerms whole;  // node_terms of every node, in `ids` order (what retrieval asks for)
};


PhraseMatcher::PhraseMatcher(std::shared_ptr<const text::WordVectors> vectors, EmbeddedTextOptions options)
    : vectors_(std::move(vectors)), options_(std::move(options)) {
  if (!vectors_) throw Error("PhraseMatcher: no word vectors given");
  text::Lemmatizer::instance();
}

PhraseMatcher::PhraseMatcher(EmbeddedTextOptions options)
    : PhraseMatcher(std::make_shared<const text::WordVectors>(text::WordVectors::open(
                        options.word_vectors.empty() ? text::default_word_vectors_path() : options.word_vectors)),
                    options) {}

PhraseVector PhraseMatcher::embed(const std::string& phrase) const { return embed_lemmas(content_lemmas(phrase)); }

PhraseVector PhraseMatcher::embed_lemmas(const std::vector<std::string>& lemmas) const {
  PhraseVector out;
  out.lemmas = join(lemmas, 0, lemmas.size());
  std::vector<double> sum(static_cast<size_t>(vectors_->dim()), 0.0);
  int known = 0;
  for (size_t i = 0; i < lemmas.size(); ++i) {
    const float* v = vectors_->find(lemmas[i]);
    if (!v) continue;
    for (int d = 0; d < vectors_->dim(); ++d) sum[d] += v[d];
    ++known;
  }
  if (known == 0) return out;
  double norm = 0.0;
  for (double x : sum) norm += x * x;
  norm = std::sqrt(norm);
  if (norm == 0.0) return out;
  out.vector.reserve(sum.size());
  for (double x : sum) out.vector.push_back(static_cast<float>(x / norm));
  return out;
}

double PhraseMatcher::similarity(const PhraseVector& a, const PhraseVector& b) const {
  if (const auto known = similarity_without_dot(a.lemmas, !a.vector.empty(), b.lemmas, !b.vector.empty())) return *known;
  double dot = 0.0;
  for (size_t d = 0; d < a.vector.size(); ++d) dot += static_cast<double>(a.vector[d]) * b.vector[d];
  return std::clamp(dot, 0.0, 1.0);
}

TermIndex PhraseMatcher::index_terms(const Scene& scene) const {
  TermIndex index;
  std::unordered_map<std::string, int> term_ids;
  auto term_id = [&](const std::string& phrase_lemmas) {
    auto [it, inserted] = term_ids.emplace(phrase_lemmas, static_cast<int>(index.terms.size()));
    if (inserted) index.terms.push_back(content_lemmas(phrase_lemmas));  // what embed() averages
    return it->second;
  };
  // A source's terms: its content lemmas one by one and in adjacent pairs (plus the whole
  // phrase for object names).
  // Captions repeat (half of them are word for word another's), so each text is read once.
  std::unordered_map<std::string_view, std::vector<int>> caption_sources;
  auto source_of = [&](const std::string& text, bool whole_phrase) {
    if (!whole_phrase) {
      const auto known = caption_sources.find(text);
      if (known != caption_sources.end()) return known->second;
    }
    const auto lemmas = content_lemmas(text);
    std::vector<int> ids;
    for (size_t i = 0; i < lemmas.size(); ++i) {
      ids.push_back(term_id(lemmas[i]));
      if (i + 1 < lemmas.size()) ids.push_back(term_id(join(lemmas, i, i + 2)));
    }
    if (whole_phrase && lemmas.size() > 2) ids.push_back(term_id(join(lemmas, 0, lemmas.size())));
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    if (!whole_phrase) caption_sources.emplace(text, ids);
    return ids;
  };
  for (const auto& id : scene.full_graph().ids()) {
    const NodeObservation* obs = scene.observations().find(id);
    if (!obs) continue;
    auto& sources = index.sources.emplace_back(id, std::vector<std::vector<int>>{}).second;
    if (options_.use_captions && obs->has_captions) {
      for (const auto& sector : obs->captions)
        for (const std::string* caption : {&sector.down, &sector.middle, &sector.top})
          if (!caption->empty()) sources.push_back(source_of(*caption, false));
    }
    if (options_.use_objects) {
      for (const auto& object : obs->objects) sources.push_back(source_of(object.name, true));
    }
  }
  return index;
}

std::shared_ptr<const PhraseMatcher::SceneTerms> PhraseMatcher::build_terms(const Scene& scene) const {
  const std::string key =
      options_.term_index_dir.empty() ? "" : term_index_key(scene, options_.use_captions, options_.use_objects);
  TermIndex index = read_or_build_cache(
      options_.term_index_dir, term_index_file_name(scene.scan(), key), "term index", [&] { return index_terms(scene); },
      [&](std::string_view text) { return decode_term_index(text, key); },
      [&](const TermIndex& built) { return encode_term_index(built, key); });
  auto terms = std::make_shared<SceneTerms>();
  terms->ids = scene.full_graph().ids();
  for (auto& [viewpoint, sources] : index.sources) terms->sources[viewpoint] = std::move(sources);
  const size_t dim = static_cast<size_t>(vectors_->dim());
  const size_t count = index.terms.size(), padded = (count + kLanes - 1) / kLanes * kLanes;
  const TermBlocks::Shape shape{count, padded * dim, static_cast<uint32_t>(kLanes), static_cast<uint32_t>(dim)};
  std::filesystem::path blocks_file;
  std::optional<TermBlocks> mapped;
  if (!key.empty()) {
    blocks_file = TermBlocks::file(options_.term_index_dir, scene.scan(),
                                   TermBlocks::key(vectors_->identity(), shape, index.terms));
    mapped = TermBlocks::map(blocks_file, shape);
  }
  terms->terms.reserve(count);
  if (mapped) {
    terms->blocks = std::move(*mapped);
    for (size_t t = 0; t < count; ++t)
      terms->terms.push_back({join(index.terms[t], 0, index.terms[t].size()), terms->blocks.has_vector()[t] != 0});
  } else {
    terms->blocks = TermBlocks(shape);
    for (size_t t = 0; t < padded; ++t) {
      PhraseVector v;
      if (t < count) {
        v = embed_lemmas(index.terms[t]);
        terms->blocks.has_vector_to_fill()[t] = v.vector.empty() ? 0 : 1;
        terms->terms.push_back({std::move(v.lemmas), !v.vector.empty()});
      }
      float* block = terms->blocks.floats_to_fill() + t / kLanes * kLanes * dim;
      for (size_t d = 0; d < dim; ++d) block[d * kLanes + t % kLanes] = v.vector.empty() ? 0.0f : v.vector[d];
    }
    if (!blocks_file.empty()) terms->blocks.write(blocks_file);
  }
  terms->classify_lemmas();
  terms->whole = node_terms(*terms, terms->ids);
  return terms;
}

std::shared_ptr<const PhraseMatcher::SceneTerms> PhraseMatcher::terms_for(const Scene& scene) const {
  {
    std::lock_guard lock(cache_mutex_);
    const auto it = cache_.find(scene.scan());
    if (it != cache_.end() && it->second->ids == scene.full_graph().ids()) return it->second;
  }
  // Built outside the lock so other scans are not held up; two threads racing on the same scan
  // build the same answer and the second simply replaces the first.
  auto built = build_terms(scene);
  std::lock_guard lock(cache_mutex_);
  cache_[scene.scan()] = built;
  return built;
}

// similarity(query, term) for each of `ids`, the same double arithmetic in the same order (so
// the same bits), a block of kLanes terms at a time.
void PhraseMatcher::score_terms(const SceneTerms& terms, const PhraseVector& query, const std::vector<int>& ids,
                                std::vector<double>& out) const {
  const size_t dim = static_cast<size_t>(vectors_->dim());
  std::vector<int> dot_ids;
  const int query_class = terms.lemma_class(query.lemmas);
  for (int t : ids) {
    if (const auto known = SceneTerms::known_similarity(query_class, query.vector.size() == dim, terms.terms[t]))
      out[t] = *known;
    else
      dot_ids.push_back(t);
  }
  std::vector<int> slot((terms.terms.size() + kLanes - 1) / kLanes, -1);  // block -> its dots
  std::vector<std::array<double, kLanes>> dots;
  for (int t : dot_ids) {
    const size_t block = static_cast<size_t>(t) / kLanes;
    if (slot[block] < 0) {
      slot[block] = static_cast<int>(dots.size());
      dot_block(query.vector.data(), terms.blocks.floats() + block * kLanes * dim, dim, dots.emplace_back().data());
    }
    out[t] = std::clamp(dots[static_cast<size_t>(slot[block])][static_cast<size_t>(t) % kLanes], 0.0, 1.0);
  }
}

// The whole graph's (kept with the terms) when `nodes` is it, else looked up.
const PhraseMatcher::NodeTerms& PhraseMatcher::asked_terms(const Scene& scene, const SceneTerms& terms,
                                                           const std::vector<ViewpointId>& nodes,
                                                           NodeTerms& looked_up) const {
  if (&nodes == &scene.full_graph().ids() || nodes == terms.ids) return terms.whole;
  looked_up = node_terms(terms, nodes);
  return looked_up;
}

PhraseMatcher::NodeTerms PhraseMatcher::node_terms(const SceneTerms& terms, const std::vector<ViewpointId>& nodes) const {
  NodeTerms asked;
  asked.sources.assign(nodes.size(), nullptr);
  std::vector<char> seen(terms.terms.size(), 0);
  for (size_t n = 0; n < nodes.size(); ++n) {
    const auto it = terms.sources.find(nodes[n]);
    if (it == terms.sources.end() || it->second.empty()) continue;
    asked.sources[n] = &it->second;
    for (const auto& source : it->second)
      for (int t : source)
        if (!seen[t]) {
          seen[t] = 1;
          asked.needed.push_back(t);
        }
  }
  return asked;
}

// A node's similarity is its best source's, its support the share of sources reaching the
// threshold; term_similarity is indexed by term id.
std::vector<PhraseMatcher::NodeMatch> PhraseMatcher::node_matches(const NodeTerms& asked,
                                                                  const double* term_similarity) const {
  std::vector<NodeMatch> out(asked.sources.size());
  for (size_t n = 0; n < asked.sources.size(); ++n) {
    if (!asked.sources[n]) continue;
    int supporting = 0;
    for (const auto& source : *asked.sources[n]) {
      double best = 0.0;
      for (int t : source) best = std::max(best, term_similarity[t]);
      out[n].similarity = std::max(out[n].similarity, best);
      if (best >= options_.threshold) ++supporting;
    }
    out[n].support = static_cast<double>(supporting) / static_cast<double>(asked.sources[n]->size());
  }
  return out;
}

// Only the terms of the asked nodes are scored: grounding asks about a few nodes, so most
// terms are never needed.
std::vector<PhraseMatcher::NodeMatch> PhraseMatcher::match(const Scene& scene, const std::string& landmark,
                                                           const std::vector<ViewpointId>& nodes) const {
  const auto terms = terms_for(scene);
  const PhraseVector query = embed(landmark);
  NodeTerms looked_up;
  const NodeTerms& asked = asked_terms(scene, *terms, nodes, looked_up);
  std::vector<double> term_similarity(terms->terms.size(), 0.0);
  score_terms(*terms, query, asked.needed, term_similarity);
  return node_matches(asked, term_similarity.data());
}

// score_terms for several queries: out[q * terms + t] is similarity(queries[q], term t), each
// dot product the same double arithmetic as similarity()'s, kQueryLanes queries by
// kTermsAtOnce terms at a time.
void PhraseMatcher::score_terms(const SceneTerms& terms, const std::vector<PhraseVector>& queries,
                                const std::vector<int>& ids, std::vector<double>& out) const {
  const size_t dim = static_cast<size_t>(vectors_->dim());
  const size_t count = terms.terms.size();
  const size_t chunks = (queries.size() + kQueryLanes - 1) / kQueryLanes;
  std::vector<double> chunk_queries(chunks * dim * kQueryLanes, 0.0);  // [chunk][dimension][lane]
  for (size_t q = 0; q < queries.size(); ++q)
    if (queries[q].vector.size() == dim)
      for (size_t d = 0; d < dim; ++d)
        chunk_queries[(q / kQueryLanes * dim + d) * kQueryLanes + q % kQueryLanes] = queries[q].vector[d];
  constexpr double kNeedsDot = -1.0;  // similarities are in [0, 1]
  std::vector<int> query_classes;
  std::vector<char> query_has_vector;
  for (const auto& query : queries) {
    query_classes.push_back(terms.lemma_class(query.lemmas));
    query_has_vector.push_back(query.vector.size() == dim);
  }
  std::vector<int> dot_ids;
  for (int t : ids) {
    const auto& term = terms.terms[t];
    bool dot = false;
    for (size_t q = 0; q < queries.size(); ++q) {
      const auto known = SceneTerms::known_similarity(query_classes[q], query_has_vector[q] != 0, term);
      out[q * count + t] = known ? *known : kNeedsDot;
      dot = dot || !known;
    }
    if (dot) dot_ids.push_back(t);
  }
  for (size_t i = 0; i < dot_ids.size(); i += kTermsAtOnce) {
    const size_t group = std::min(kTermsAtOnce, dot_ids.size() - i);
    std::array<const float*, kTermsAtOnce> columns;
    for (size_t k = 0; k < kTermsAtOnce; ++k) {
      const auto t = static_cast<size_t>(dot_ids[i + std::min(k, group - 1)]);  // a short group repeats its last
      columns[k] = terms.blocks.floats() + t / kLanes * kLanes * dim + t % kLanes;
    }
    for (size_t c = 0; c < chunks; ++c) {
      std::array<double, kTermsAtOnce * kQueryLanes> dots;
      dot_terms(chunk_queries.data() + c * dim * kQueryLanes, columns.data(), dim, dots.data());
      for (size_t k = 0; k < group; ++k)
        for (size_t l = 0; l < kQueryLanes && c * kQueryLanes + l < queries.size(); ++l) {
          double& cell = out[(c * kQueryLanes + l) * count + static_cast<size_t>(dot_ids[i + k])];
          if (cell == kNeedsDot) cell = std::clamp(dots[k * kQueryLanes + l], 0.0, 1.0);
        }
    }
  }
}

std::vector<std::vector<PhraseMatcher::NodeMatch>> PhraseMatcher::match(const Scene& scene,
                                                                        const std::vector<std::string>& landmarks,
                                                                        const std::vector<ViewpointId>& nodes) const {
  const auto terms = terms_for(scene);
  std::vector<PhraseVector> queries;
  queries.reserve(landmarks.size());
  for (const auto& landmark : landmarks) queries.push_back(embed(landmark));
  NodeTerms looked_up;
  const NodeTerms& asked = asked_terms(scene, *terms, nodes, looked_up);
  const size_t count = terms->terms.size();
  std::vector<double> term_similarity(queries.size() * count, 0.0);
  score_terms(*terms, queries, asked.needed, term_similarity);
  std::vector<std::vector<NodeMatch>> out;
  out.reserve(queries.size());
  for (size_t q = 0; q < queries.size(); ++q) out.push_back(node_matches(asked, term_similarity.data() + q * count));
  return out;
}

}  // namespace travel
