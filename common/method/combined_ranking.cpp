#include "common/method/combined_ranking.hpp"

#include <algorithm>
#include <cmath>

#include "common/core/error.hpp"
#include "common/method/actions.hpp"

namespace travel {

double landmark_coverage(const GroundingMatrix& a) {
  const size_t rows = a.size();
  if (rows == 0) return 0.0;
  const size_t cols = a[0].size();
  std::vector<double> previous(cols + 1, 0.0), current(cols + 1, 0.0);
  for (size_t i = 1; i <= rows; ++i) {
    if (a[i - 1].size() != cols) throw Error("landmark coverage: grounding matrix rows differ in length");
    current[0] = 0.0;
    for (size_t j = 1; j <= cols; ++j)
      current[j] = std::max({previous[j], current[j - 1], previous[j - 1] + a[i - 1][j - 1]});
    std::swap(previous, current);
  }
  return previous[cols] / static_cast<double>(rows);
}

bool turn_agrees(InstructionCues::Turn turn, double deg) {
  switch (turn) {
    case InstructionCues::Turn::kLeft: return deg < -kTurnMinDeg && deg > -kTurnMaxDeg;
    case InstructionCues::Turn::kRight: return deg > kTurnMinDeg && deg < kTurnMaxDeg;
    case InstructionCues::Turn::kAround: return std::abs(deg) > kAroundMinDeg;
    case InstructionCues::Turn::kNone: return false;
  }
  return false;
}

bool floor_agrees(InstructionCues::Vertical vertical, double rise) {
  switch (vertical) {
    case InstructionCues::Vertical::kUp: return rise > kFloorChangeM;
    case InstructionCues::Vertical::kDown: return rise < -kFloorChangeM;
    case InstructionCues::Vertical::kLevel: return std::abs(rise) < kFloorChangeM;
    case InstructionCues::Vertical::kUnknown: return true;
  }
  return true;
}

bool RankingWeights::monotone_in_grounding() const {
  for (RankingTerm t : kGroundedTerms)
    if (!(terms[t] >= 0)) return false;
  return true;
}

RankingTerms ranking_terms(const PathFeatures& path, const GroundingMatrix& a, const InstructionCues& cues,
                           const LengthPrior& prior) {
  RankingTerms t{};
  t[kGoalTerm] = path.goal_score;
  t[kAlignmentTerm] = landmark_coverage(a);
  t[kLengthPriorTerm] = prior.log_probability(cues.words, path.hops);
  t[kDirectionTerm] = turn_agrees(cues.first_turn, path.first_turn_deg) ? 1.0 : 0.0;
  t[kFloorTerm] = floor_agrees(cues.vertical, path.rise) ? 1.0 : 0.0;
  t[kPenultimateTerm] = a.size() >= 2 && !a[a.size() - 2].empty() ? a[a.size() - 2].back() : 0.0;
  t[kPerHopTerm] = -static_cast<double>(path.hops);
  const ActionMatch m = match_actions(cues.actions, path.actions);
  t[kTurnsTerm] = m.turns_matched;
  t[kTurnsExtraTerm] = -m.turns_extra;
  t[kLastTurnTerm] = m.last_turn_agrees ? 1.0 : 0.0;
  t[kClimbsTerm] = m.climbs_matched;
  t[kClimbsExtraTerm] = -m.climbs_extra;
  if (!a.empty() && !a.back().empty()) t[kLastSeenTerm] = *std::max_element(a.back().begin(), a.back().end());
  return t;
}

double combined_score(const PathFeatures& path, const GroundingMatrix& a, const InstructionCues& cues,
                      const LengthPrior& prior, const RankingWeights& w) {
  const RankingTerms t = ranking_terms(path, a, cues, prior);
  double s = 0.0;
  for (size_t k = 0; k < kRankingTermCount; ++k) s += w.terms[k] * t[k];
  return s;
}

std::vector<double> combined_scores(const std::vector<PathFeatures>& paths,
                                    const std::vector<GroundingMatrix>& matrices, const InstructionCues& cues,
                                    const LengthPrior& prior, const RankingWeights& w) {
  if (matrices.size() != paths.size())
    throw Error("combined ranking: " + std::to_string(matrices.size()) + " grounding matrices for " +
                std::to_string(paths.size()) + " hypotheses");
  std::vector<double> scores;
  scores.reserve(paths.size());
  for (size_t h = 0; h < paths.size(); ++h) scores.push_back(combined_score(paths[h], matrices[h], cues, prior, w));
  return scores;
}

}  // namespace travel
