#pragma once
// Beyond the paper: rank hypotheses by everything the instruction says, not alignment alone.
// A hypothesis's score is the weighted sum of its terms, each weight named in the config's
// method.weights (as RankingWeights names them):
//   goal          the retrieval score of the hypothesis's goal
//   alignment     landmark coverage: the best monotone one-to-one matching of the landmarks to
//                 the path's nodes (graded cells), divided by R
//   length_prior  log P(hops | instruction length)          (LengthPrior)
//   direction     [the first step turns the way the instruction says]
//   floor         [the goal's height change agrees with "up/down the stairs", or stays on the
//                 floor when no stairs are mentioned]
//   penultimate   the grounding of the second-to-last landmark at the goal ("walk into the
//                 kitchen and stop by the fridge": the goal is in the kitchen)
//   per_hop       minus the path's steps
//   turns         the instruction's turns the path makes in order (actions.hpp: the longest
//                 common subsequence of the two turn sequences)
//   turns_extra   minus the path's turns that are not among them
//   last_turn     [the instruction's last turn is the path's last turn]
//   climbs        the instruction's climbs (up / down the stairs) the path makes in order
//   climbs_extra  minus the path's climbs that are not among them
//   last_seen     the best grounding of the last landmark anywhere on the path
// The default weights were fitted on R2R train (travel fit-ranking; BENCHMARKS.md says how),
// never on val seen.
#include <array>
#include <string_view>
#include <vector>

#include "common/method/hypotheses.hpp"
#include "common/method/instruction_cues.hpp"
#include "common/method/length_prior.hpp"
#include "common/domain/types.hpp"

namespace travel {

enum RankingTerm : size_t {
  kGoalTerm,
  kAlignmentTerm,
  kLengthPriorTerm,
  kDirectionTerm,
  kFloorTerm,
  kPenultimateTerm,
  kPerHopTerm,
  kTurnsTerm,
  kTurnsExtraTerm,
  kLastTurnTerm,
  kClimbsTerm,
  kClimbsExtraTerm,
  kLastSeenTerm,
  kRankingTermCount
};
inline constexpr std::array<std::string_view, kRankingTermCount> kRankingTermNames = {
    "goal",  "alignment",   "length_prior", "direction", "floor",        "penultimate", "per_hop",
    "turns", "turns_extra", "last_turn",    "climbs",    "climbs_extra", "last_seen"};
// The terms read from the grounding matrix: their weights must be >= 0 for lazy grounding's
// bound (a score never falls when a cell grows).
inline constexpr std::array<RankingTerm, 3> kGroundedTerms = {kAlignmentTerm, kPenultimateTerm, kLastSeenTerm};

using RankingTerms = std::array<double, kRankingTermCount>;

struct RankingWeights {
  // configs/local.yaml's values, in kRankingTermNames order.
  RankingTerms terms = {2.080, 4.609, 0.254, 0.576, 0.985, 0.841, 0.043, 0.802, 0.304, 0.344, 1.930, 0.670, 0.380};
  // all_nodes: added to each goal's score, times the evidence that the goal is in the room the
  // instruction ends in (room_cues.hpp).
  double goal_room = 1.0;
  // all_nodes, REVERIE: added to each node's score, times its object evidence (the evidence of
  // its best candidate, from every viewpoint that sees it; common/backends/object_pointer.hpp).
  double goal_object = 0.0;

  double& operator[](RankingTerm t) { return terms[t]; }
  double operator[](RankingTerm t) const { return terms[t]; }
  // Whether every grounded term's weight is >= 0.
  bool monotone_in_grounding() const;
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

// One hypothesis's terms, unweighted.
RankingTerms ranking_terms(const PathFeatures& path, const GroundingMatrix& a, const InstructionCues& cues,
                           const LengthPrior& prior);

// One hypothesis's score: its terms weighted. It never decreases when a cell of `a` grows while
// weights.monotone_in_grounding() (lazy grounding bounds it that way).
double combined_score(const PathFeatures& path, const GroundingMatrix& a, const InstructionCues& cues,
                      const LengthPrior& prior, const RankingWeights& weights);

std::vector<double> combined_scores(const std::vector<PathFeatures>& paths,
                                    const std::vector<GroundingMatrix>& matrices, const InstructionCues& cues,
                                    const LengthPrior& prior, const RankingWeights& weights);

}  // namespace travel
