#pragma once
// Step 5: the hypotheses scored and one chosen per repeat (alignment, combined or rating),
// and the few of them a result writes.
#include <cstddef>
#include <string>
#include <vector>

#include "common/backends/path_rater.hpp"
#include "common/domain/episode.hpp"
#include "common/domain/episode_result.hpp"
#include "common/env/scene.hpp"
#include "common/method/combined_ranking.hpp"
#include "common/method/hypotheses.hpp"
#include "common/method/hypothesis_table.hpp"
#include "common/method/instruction_cues.hpp"
#include "common/method/method_options.hpp"

namespace travel {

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

}  // namespace travel
