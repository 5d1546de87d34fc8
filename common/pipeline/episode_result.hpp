#pragma once
// What the pipeline learnt about one episode, from landmarks to metrics: enough to read a
// failure off one line of episodes.jsonl.
#include <string>
#include <vector>

#include "common/domain/episode.hpp"
#include "common/method/hypotheses.hpp"
#include "common/metrics/path_metrics.hpp"
#include "common/pipeline/episode_usage.hpp"
#include "common/backends/backends.hpp"

namespace travel {

struct EpisodeResult {
  Episode episode;
  std::vector<std::string> landmarks;
  std::vector<ScoredNode> goals;
  std::vector<ViewpointId> retrieved_last;  // the retriever's 10 best goals, for the last landmark (Table 1)
  std::vector<Hypothesis> hypotheses;
  std::vector<GroundingMatrix> grounding;  // one matrix per hypothesis, landmarks x path nodes
  std::vector<double> scores;              // Pano2Land score per hypothesis
  std::vector<int> chosen;                 // per repeat: index into hypotheses, -1 = stay at the start
  std::string note;                        // why there was nothing to choose from, if so
  std::string error;                       // non-empty: the episode failed and has no metrics
  EpisodeUsage usage;                      // what its model calls cost, failed or not

  // Filled by evaluate_episode.
  std::vector<metrics::PathMetrics> repeat_metrics;
  bool any_hypothesis_close = false;  // the paper's "hypothesis accuracy" for this episode
  bool reference_on_map = true;       // every reference viewpoint is on the planning map

  bool ok() const { return error.empty(); }
  // The path chosen in repeat r: the hypothesis, or the start alone when there was none.
  Path chosen_path(size_t repeat = 0) const;

  // Grounding counts, for Approach I. The pipeline calls count_grounding with
  // how many nodes it asked the grounder about and how many path nodes all its hypotheses
  // have (a node shared by hypotheses counted for each), before anything trims the
  // hypotheses; where it did not (a pipeline that does not count), they are worked out from
  // the result. All 0 when nothing was grounded (Approach II rates whole paths instead).
  void count_grounding(size_t grounded_nodes, size_t path_nodes);
  // The grounding cells the paper's procedure asks for: every hypothesis's path nodes x the
  // landmarks (a node shared by hypotheses counted for each).
  int64_t grounding_cells_naive() const;
  // The nodes the grounder is asked about (with landmarks to ground), each once with all its
  // landmarks: the distinct nodes of all hypotheses.
  int64_t grounding_nodes() const;
  // The model calls made for grounding, cache hits excluded; with a grounder that asks no
  // model (the embedded one), what a VLM grounder would have been asked: one call per node.
  int64_t grounding_calls() const;
};

}  // namespace travel
