#include "common/method/combined_ranking.hpp"

#include <algorithm>
#include <cmath>

#include "common/core/error.hpp"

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

double combined_score(const PathFeatures& path, const GroundingMatrix& a, const InstructionCues& cues,
                      const LengthPrior& prior, const RankingWeights& w) {
  double s = w.goal * path.goal_score + w.alignment * landmark_coverage(a) +
             w.length_prior * prior.log_probability(cues.words, path.hops);
  if (turn_agrees(cues.first_turn, path.first_turn_deg)) s += w.direction;
  if (floor_agrees(cues.vertical, path.rise)) s += w.floor;
  if (a.size() >= 2 && !a[a.size() - 2].empty()) s += w.penultimate * a[a.size() - 2].back();
  return s - w.per_hop * path.hops;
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
