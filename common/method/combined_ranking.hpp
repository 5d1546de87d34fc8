#pragma once
// Beyond the paper: rank hypotheses by everything the instruction says, not alignment alone.
//   score = goal            * the retrieval score of the hypothesis's goal
//         + alignment       * landmark coverage: the best monotone one-to-one matching of the
//                             landmarks to the path's nodes (graded cells), divided by R
//         + length_prior    * log P(hops | instruction length)          (LengthPrior)
//         + direction       * [the first step turns the way the instruction says]
//         + floor           * [the goal's height change agrees with "up/down the stairs", or
//                              stays on the floor when no stairs are mentioned]
//         + penultimate     * the grounding of the second-to-last landmark at the goal ("walk
//                              into the kitchen and stop by the fridge": the goal is in the kitchen)
// Weights were chosen on R2R train (BENCHMARKS.md says how), never on val seen.
#include <vector>

#include "common/method/hypotheses.hpp"
#include "common/method/instruction_cues.hpp"
#include "common/method/length_prior.hpp"
#include "common/domain/types.hpp"

namespace travel {

struct RankingWeights {
  double goal = 1.0;
  double alignment = 2.0;
  double length_prior = 0.15;
  double direction = 0.3;
  double floor = 0.5;
  double penultimate = 0.25;
  // all_nodes: added to each goal's score, times the evidence that the goal is in the room the
  // instruction ends in (room_cues.hpp).
  double goal_room = 1.0;
  double per_hop = 0.1;  // subtracted for each step of the path
};

// Thresholds of the geometric cues.
inline constexpr double kTurnMinDeg = 20.0;      // a "left"/"right" first step turns at least this much
inline constexpr double kTurnMaxDeg = 160.0;     // and less than this (beyond is "around")
inline constexpr double kAroundMinDeg = 110.0;
inline constexpr double kFloorChangeM = 1.0;     // a rise beyond this changes floor

// The best monotone matching of landmarks (rows) to path nodes (columns), each landmark to at
// most one node and each node to at most one landmark, as a share of the landmarks:
//   cov[i][j] = max(cov[i-1][j], cov[i][j-1], cov[i-1][j-1] + A[i][j]);  coverage = cov[R][C] / R.
// Example: A = {{1, 0, 0}, {0, 0, 0.5}} -> (1 + 0.5) / 2 = 0.75.
double landmark_coverage(const GroundingMatrix& a);

bool turn_agrees(InstructionCues::Turn turn, double first_turn_deg);
bool floor_agrees(InstructionCues::Vertical vertical, double rise);

// One hypothesis's score. It never decreases when a cell of `a` grows while the alignment
// and penultimate weights are >= 0 (lazy grounding bounds it that way).
double combined_score(const PathFeatures& path, const GroundingMatrix& a, const InstructionCues& cues,
                      const LengthPrior& prior, const RankingWeights& weights);

std::vector<double> combined_scores(const std::vector<PathFeatures>& paths,
                                    const std::vector<GroundingMatrix>& matrices, const InstructionCues& cues,
                                    const LengthPrior& prior, const RankingWeights& weights);

}  // namespace travel
