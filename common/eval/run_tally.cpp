#include "common/eval/run_tally.hpp"

#include <set>

#include "common/eval/observations_missing.hpp"
#include "common/eval/retrieval_precision.hpp"

namespace travel {

namespace {

EpisodeResult summary_part(EpisodeResult&& r) {
  EpisodeResult slim;
  const int64_t cells = r.grounding_cells_naive(), nodes = r.grounding_nodes();
  slim.episode.id = std::move(r.episode.id);
  slim.episode.scan = std::move(r.episode.scan);
  if (!r.episode.reference.empty()) slim.episode.reference = {std::move(r.episode.reference.back())};
  slim.episode.has_reference = r.episode.has_reference;
  if (!r.landmarks.empty()) slim.landmarks = {std::move(r.landmarks.back())};
  slim.retrieved_last = std::move(r.retrieved_last);
  slim.error = std::move(r.error);
  slim.usage = std::move(r.usage);
  slim.usage.grounding_cells_naive = cells;
  slim.usage.grounding_nodes = nodes;
  slim.usage.grounding_counted = true;
  slim.repeat_metrics = std::move(r.repeat_metrics);
  slim.any_hypothesis_close = r.any_hypothesis_close;
  slim.reference_on_map = r.reference_on_map;
  return slim;
}

size_t bytes_of(const EpisodeResult& slim) {
  size_t bytes = sizeof(EpisodeResult) + slim.episode.id.size() + slim.episode.scan.size() + slim.error.size() +
                 slim.repeat_metrics.size() * sizeof(metrics::PathMetrics);
  for (const auto& id : slim.retrieved_last) bytes += sizeof id + id.size();
  for (const auto& l : slim.landmarks) bytes += sizeof l + l.size();
  return bytes + 64 * slim.usage.stages.size();
}

}  // namespace

void RunTally::add(uint64_t sequence, EpisodeResult&& evaluated) {
  EpisodeResult slim = summary_part(std::move(evaluated));
  if (const auto earlier = kept_.find(sequence); earlier != kept_.end()) bytes_ -= bytes_of(earlier->second);
  bytes_ += bytes_of(slim);
  kept_[sequence] = std::move(slim);
}

void RunTally::clear() {
  kept_.clear();
  bytes_ = 0;
}

Summary RunTally::summary() const {
  std::vector<EpisodeResult> results;
  results.reserve(kept_.size());
  std::set<std::string> scans;
  for (const auto& [sequence, result] : kept_) {
    results.push_back(result);
    scans.insert(result.episode.scan);
  }
  Summary summary = summarize(results, repeats_, success_ndtw_);
  summary.observations_missing = find_observations_missing(world_, scans);
  summary.retrieval_precision = precision_of_results(world_, results);
  return summary;
}

nlohmann::json summary_document(const Summary& summary, const nlohmann::json& fields) {
  nlohmann::json document = summary_to_json(summary);
  for (const auto& [key, value] : fields.items()) document[key] = value;
  return document;
}

}  // namespace travel
