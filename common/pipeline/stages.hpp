#pragma once
// The TRAVEL stages as plain functions over plain data. The in-process pipeline calls them
// directly; each service wraps one of them behind the broker.
#include <cstdint>
#include <string>
#include <vector>

#include <memory>

#include "common/env/data_root.hpp"
#include "common/env/scene.hpp"
#include "common/env/world.hpp"
#include "common/method/combined_ranking.hpp"
#include "common/method/method_options.hpp"
#include "common/method/hypotheses.hpp"
#include "common/method/hypothesis_table.hpp"
#include "common/method/instruction_cues.hpp"
#include "common/method/length_prior.hpp"
#include "common/pipeline/episode_result.hpp"
#include "common/backends/backends.hpp"
#include "common/backends/path_rater.hpp"

namespace travel {

// Fits the length prior on `split` of the data root when the ranking needs one; throws
// travel::Error naming the file when it is missing.
void prepare_method(MethodOptions& options, const DataRoot& root, const std::string& split = "train");

// The top of the retriever's ranking a result keeps (retrieved_last): the paper's Table 1
// scores last-landmark retrieval at 10.
inline constexpr int kRetrievedLast = 10;

// The first kRetrievedLast ids of the retriever's ranking, best first; under top_k the ranking
// is then cut to the top_k goals that paths are planned to.
std::vector<ViewpointId> take_retrieved_last(std::vector<ScoredNode>& ranking, const MethodOptions& options);

// Step 3 with the configured mode, and the geometry the combined ranking reads.
HypothesisPlan plan_stage(const NavGraph& map, const ViewpointId& start, double heading,
                          const std::vector<ScoredNode>& goals, size_t landmark_count, const MethodOptions& options);
// all_nodes from every planning-map node's score in map order (node_scores); throws
// travel::Error under top_k or when the scores do not fit the map.
HypothesisPlan plan_stage(const NavGraph& map, const ViewpointId& start, double heading,
                          const std::vector<double>& node_scores, const MethodOptions& options);

// The note of an episode whose hypotheses were all shorter than its landmark list.
inline constexpr const char* kKeptShortNote = "every hypothesis is shorter than the landmark list; all kept";

// An error record: the episode, the reason (made valid UTF-8: it may quote a model server's
// reply, and episodes.jsonl and the wire take only UTF-8), nothing else.
EpisodeResult failed_result(const Episode& episode, std::string error);

// The distinct nodes of all hypotheses, in first-seen order: each is grounded once however
// many hypotheses share it.
std::vector<ViewpointId> distinct_nodes(const std::vector<Hypothesis>& hypotheses);

// Cuts each hypothesis's matrix out of one matrix over `nodes` (landmarks x nodes).
std::vector<GroundingMatrix> hypothesis_matrices(const std::vector<Hypothesis>& hypotheses,
                                                 const std::vector<ViewpointId>& nodes,
                                                 const GroundingMatrix& node_matrix);

struct Alignment {
  std::vector<double> scores;
  std::vector<int> chosen;  // per repeat
};
// The ranking score of one hypothesis (alignment: Pano2Land; combined: combined_score);
// `cues` are only read by the combined ranking.
double ranking_score(const PathFeatures& path, const GroundingMatrix& matrix, const InstructionCues& cues,
                     const MethodOptions& options);

Alignment align_hypotheses(const std::vector<GroundingMatrix>& matrices, const MethodOptions& options,
                           const std::string& episode_id);

// Step 5 with the configured ranking (alignment or combined; rating has its own function).
Alignment rank_hypotheses(const std::vector<PathFeatures>& paths, const std::vector<GroundingMatrix>& matrices,
                          const std::string& instruction, const MethodOptions& options,
                          const std::string& episode_id);

// With many hypotheses, keeps the `keep` best-scoring ones and every chosen one (in their
// original order) so a result line stays readable; chosen indices are remapped. Returns the
// original indices of the hypotheses kept (all of them when none is dropped).
std::vector<size_t> keep_best_hypotheses(EpisodeResult& result, size_t keep);
// keep_best_hypotheses with options.keep_hypotheses under all_nodes; otherwise keeps them all.
std::vector<size_t> keep_written_hypotheses(EpisodeResult& result, const MethodOptions& options);
// The same for a result ranked over `ranked` (its scores and choices index them): the kept ones
// become result.hypotheses, the rest are never turned into Hypothesis values.
std::vector<size_t> keep_written_hypotheses(EpisodeResult& result, const HypothesisTable& ranked,
                                            const MethodOptions& options);

// Approach II: the rater's 1-5 rating of each hypothesis are the scores; the best wins, ties
// broken as for alignment.
Alignment rate_hypotheses(const Scene& scene, const PathRater& rater, const Episode& episode,
                          const std::vector<std::string>& landmarks, const std::vector<Hypothesis>& hypotheses,
                          const MethodOptions& options);

// Throws travel::Error naming the episode and viewpoint when the episode's start or reference
// is not in the scan's navigation graph.
void validate_episode(const Scene& scene, const Episode& episode);

// Metrics of every repeat's chosen path and of the hypotheses, on the full graph.
void evaluate_episode(const Scene& scene, const MethodOptions& options, EpisodeResult& result);

// The failed episode (failed_result) scored as the agent that never moved, as the field scores a
// missing prediction: every repeat's path is [start] (SR 0, NE the start's distance to the goal,
// TL 0), no hypothesis close. Left unscored (no metrics) when its scan or path cannot be read.
EpisodeResult failed_as_never_moved(const World& world, const MethodOptions& options, const Episode& episode,
                                    std::string error);

}  // namespace travel
