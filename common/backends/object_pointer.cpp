#include "common/backends/object_pointer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "common/backends/object_boxes.hpp"
#include "common/core/error.hpp"
#include "common/text/lemmatizer.hpp"
#include "common/text/tokenizer.hpp"

namespace travel {

namespace {

// The caption's terms as the matcher's sources have them: content lemmas, one by one and in
// adjacent pairs.
std::vector<std::string> caption_terms(const std::string& caption) {
  auto& lemmatizer = text::Lemmatizer::instance();
  std::vector<std::string> lemmas;
  for (const auto& w : text::words(caption))
    if (!text::is_stop_word(w)) lemmas.push_back(lemmatizer.noun_lemma(w));
  std::vector<std::string> terms;
  for (size_t i = 0; i < lemmas.size(); ++i) {
    terms.push_back(lemmas[i]);
    if (i + 1 < lemmas.size()) terms.push_back(lemmas[i] + " " + lemmas[i + 1]);
  }
  return terms;
}

const std::string& caption_at(const NodeObservation& node, int sector, int row) {
  const CaptionSector& s = node.captions[static_cast<size_t>(sector)];
  return row == 0 ? s.down : row == 1 ? s.middle : s.top;
}

}  // namespace

ObjectPointer::ObjectPointer(std::shared_ptr<const PhraseMatcher> matcher, std::shared_ptr<const PointerPrior> prior,
                             double prior_weight, double anchor_weight)
    : matcher_(std::move(matcher)), prior_(std::move(prior)), prior_weight_(prior_weight), anchor_weight_(anchor_weight) {
  if (!matcher_) throw Error("ObjectPointer: no phrase matcher given");
}

int ObjectPointer::sector_of(int view, const std::array<int, 4>& box) {
  const double focal = (kViewHeight / 2) / std::tan(std::numbers::pi / 6);  // 60 degrees vertical field
  const double centre = box[0] + box[2] / 2.0;
  const double offset = std::atan2(centre - kViewWidth / 2, focal) * 180 / std::numbers::pi;
  double heading = 30.0 * (view % 12) + offset;
  heading = std::fmod(std::fmod(heading, 360.0) + 360.0, 360.0);
  return std::min(7, static_cast<int>(heading / 45.0));
}

std::vector<PointedObject> ObjectPointer::point(const Scene& scene, const std::string& target,
                                                const std::vector<ViewpointId>& nodes, const std::string& anchor) const {
  std::vector<PointedObject> out;
  if (target.empty()) return out;
  const PhraseVector query = matcher_->embed(target);
  const bool anchored = anchor_weight_ != 0 && !anchor.empty();
  const PhraseVector anchor_query = anchored ? matcher_->embed(anchor) : PhraseVector{};
  const bool names = matcher_->options().use_objects;
  const bool captions = matcher_->options().use_captions;
  // A caption's best term's similarity to the target and to the anchor; captions repeat within
  // and across nodes.
  std::unordered_map<std::string, std::pair<double, double>> by_text;
  const auto caption_similarity = [&](const std::string& caption) {
    const auto [it, inserted] = by_text.emplace(caption, std::pair{0.0, 0.0});
    if (inserted)
      for (const auto& term : caption_terms(caption)) {
        const PhraseVector embedded = matcher_->embed(term);
        it->second.first = std::max(it->second.first, matcher_->similarity(query, embedded));
        if (anchored) it->second.second = std::max(it->second.second, matcher_->similarity(anchor_query, embedded));
      }
    return it->second;
  };
  // Each node's candidates with their boxes' evidence there, and each object's over all `nodes`;
  // `weighted` the target's, `anchor` the anchor's.
  struct Candidate {
    const ObjectSighting* object;
    double area, weighted, anchor;
  };
  struct Evidence {
    double area = 0, weighted = 0, anchor = 0;
    int viewpoints = 0;
  };
  std::vector<std::pair<const ViewpointId*, std::vector<Candidate>>> seen;
  std::unordered_map<int, Evidence> evidence;
  for (const auto& id : nodes) {
    const NodeObservation* node = scene.observations().find(id);
    if (!node) continue;
    std::vector<Candidate> candidates;
    for (const auto& object : node->objects) {
      if (object.views.empty()) continue;  // within 3 m but hidden: nothing to point at
      double area = 0, weighted = 0, anchor_weighted = 0;
      for (size_t i = 0; i < object.views.size(); ++i) {
        const int view = object.views[i];
        const std::array<int, 4> box = box_in_view(object, i);
        const double share = view_share(box);
        area += share;
        const int row = std::clamp(view / 12, 0, 2);
        if (captions && node->has_captions) {
          const auto [to_target, to_anchor] = caption_similarity(caption_at(*node, sector_of(view, box), row));
          weighted += share * to_target;
          anchor_weighted += share * to_anchor;
        }
      }
      candidates.push_back({&object, area, weighted, anchor_weighted});
      Evidence& e = evidence[object.id];
      e.area += area;
      e.weighted += weighted;
      e.anchor += anchor_weighted;
      ++e.viewpoints;
    }
    if (!candidates.empty()) seen.emplace_back(&id, std::move(candidates));
  }
  // Each object's evidence is shrunk towards the mean over every box (kPrior of a view's area of
  // it), so that an object seen in a few small boxes does not outscore one seen large and often.
  double area = 0, weighted = 0, anchor_weighted = 0;
  for (const auto& [id, candidates] : seen)
    for (const auto& c : candidates) area += c.area, weighted += c.weighted, anchor_weighted += c.anchor;
  const double mean_share = area > 0 ? kPrior * weighted / area : 0;
  const double anchor_mean_share = area > 0 ? kPrior * anchor_weighted / area : 0;
  const std::string word = prior_ ? PointerPrior::word_of(target) : std::string();
  for (const auto& [id, candidates] : seen) {
    double best = -1, evidence_here = -1;
    int chosen = 0;
    for (const auto& c : candidates) {
      const Evidence& e = evidence.at(c.object->id);
      const double size = kSizeWeight * std::min(1.0, c.area);
      double score = (e.weighted + mean_share) / (e.area + kPrior) + size;
      double mean = (e.area > 0 ? e.weighted / e.area : 0) + size;
      if (prior_) {
        const double geometry = prior_weight_ * prior_->log_ratio(word, PointerPrior::bins_of(*c.object, e.viewpoints));
        score += geometry;
        mean += geometry;
      }
      if (anchored) {
        const double near = anchor_weight_ * (e.anchor + anchor_mean_share) / (e.area + kPrior);
        score += near;
        mean += near;
      }
      if (names) {
        const double name = 2 * matcher_->similarity(query, matcher_->embed(c.object->name));
        score += name;
        mean += name;
      }
      if (score > best || (score == best && c.object->id < chosen)) {
        best = score;
        chosen = c.object->id;
      }
      evidence_here = std::max(evidence_here, mean);
    }
    out.push_back({*id, chosen, evidence_here});
  }
  return out;
}

}  // namespace travel
