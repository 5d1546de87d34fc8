#pragma once
// What the pipeline learnt about one episode, from landmarks to metrics: enough to read a
// failure off one line of episodes.jsonl.
#include <optional>
#include <string>
#include <vector>

#include "common/domain/episode.hpp"
#include "common/domain/episode_usage.hpp"
#include "common/domain/hypothesis.hpp"
#include "common/domain/path_metrics.hpp"
#include "common/domain/types.hpp"

namespace travel {

struct EpisodeResult {
  Episode episode;
  std::vector<std::string> landmarks;
  std::string target;  // REVERIE: the object the instruction asks for (object_target.hpp)
  std::vector<ScoredNode> goals;
  std::vector<ViewpointId> retrieved_last;  // the retriever's 10 best goals, for the last landmark (Table 1)
  std::vector<Hypothesis> hypotheses;
  std::vector<GroundingMatrix> grounding;  // one matrix per hypothesis, landmarks x path nodes
  std::vector<double> scores;              // Pano2Land score per hypothesis
  std::vector<int> chosen;                 // per repeat: index into hypotheses, -1 = stay at the start
  std::string note;                        // why there was nothing to choose from, if so
  std::string error;                       // non-empty: the episode failed and has no metrics
  EpisodeUsage usage;                      // what its model calls cost, failed or not
  // REVERIE: the object id the agent points at from its stop (predObjId); none when unset.
  std::optional<int> pointed_object;

  // Filled by evaluate_episode.
  std::vector<metrics::PathMetrics> repeat_metrics;
  bool any_hypothesis_close = false;  // the paper's "hypothesis accuracy" for this episode
  bool reference_on_map = true;       // every reference viewpoint is on the planning map

  bool ok() const { return error.empty(); }
  // The path chosen in repeat r: the hypothesis, or the start alone when there was none.
  Path chosen_path(size_t repeat = 0) const;

  // Grounding counts (Approach I; all 0 when nothing was grounded): the pipeline reports the
  // distinct nodes it asked about and its hypotheses' path nodes before any trim; a result
  // without them has them worked out from what it holds.
  void count_grounding(size_t grounded_nodes, size_t path_nodes);
  int64_t grounding_cells_naive() const;  // every hypothesis's path nodes x the landmarks
  int64_t grounding_nodes() const;        // the distinct nodes, each asked once with all landmarks
  // Model calls made for grounding, cache hits excluded; an embedded grounder counts the one
  // call per node a VLM grounder would make.
  int64_t grounding_calls() const;
};

}  // namespace travel
