#include "common/pipeline/grounding_schedule.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include "common/core/error.hpp"

namespace travel {

namespace {

bool bound_holds(const MethodOptions& options) {
  if (options.ranking == Ranking::kAlignment) return true;
  if (options.ranking == Ranking::kCombined) return options.weights.alignment >= 0 && options.weights.penultimate >= 0;
  return false;
}

}  // namespace

GroundingSchedule::GroundingSchedule(const std::vector<Hypothesis>& hypotheses, size_t landmarks,
                                     const std::string& instruction, const MethodOptions& options)
    : paths_(path_features(hypotheses)),
      landmarks_(landmarks),
      cues_(options.ranking == Ranking::kCombined ? read_cues(instruction) : InstructionCues{}),
      options_(options),
      lazy_(options.lazy_grounding && bound_holds(options)),
      bar_rank_(options.hypotheses == HypothesisMode::kAllNodes
                    ? static_cast<size_t>(std::max(1, options.keep_hypotheses))
                    : 1) {
  if (lazy_ && options.ranking == Ranking::kCombined && !options.length_prior)
    throw Error("combined ranking without a length prior (prepare_method was not called)");
  path_columns_.reserve(hypotheses.size());
  for (const auto& h : hypotheses) {
    auto& columns = path_columns_.emplace_back();
    columns.reserve(h.path.size());
    for (const auto& vp : h.path) {
      auto [it, inserted] = column_.emplace(vp, nodes_.size());
      if (inserted) nodes_.push_back(vp);
      columns.push_back(it->second);
    }
  }
  answers_.resize(nodes_.size());
  hypotheses_of_column_.resize(nodes_.size());
  missing_.resize(paths_.size());
  for (size_t h = 0; h < paths_.size(); ++h) {
    missing_[h] = path_columns_[h].size();
    for (size_t c : path_columns_[h])
      if (hypotheses_of_column_[c].empty() || hypotheses_of_column_[c].back() != h) hypotheses_of_column_[c].push_back(h);
  }
  bound_.assign(paths_.size(), 0.0);
  bound_stale_.assign(paths_.size(), 1);
}

bool GroundingSchedule::finished(size_t h) const { return landmarks_ == 0 || missing_[h] == 0; }

void GroundingSchedule::fill(size_t h, double unknown, GroundingMatrix& out) const {
  const auto& columns = path_columns_[h];
  out.resize(landmarks_);
  for (auto& row : out) row.assign(columns.size(), unknown);
  for (size_t j = 0; j < columns.size(); ++j)
    if (const auto& answer = answers_[columns[j]])
      for (size_t i = 0; i < landmarks_; ++i) out[i][j] = (*answer)[i];
}

void GroundingSchedule::ranking_matrix(size_t h, GroundingMatrix& out) const { fill(h, 1.0, out); }

std::vector<ViewpointId> GroundingSchedule::next_round() {
  if (landmarks_ == 0 || nodes_.empty()) return {};
  if (!lazy_) {
    if (asked_everything_) return {};
    asked_everything_ = true;
    std::vector<ViewpointId> all;
    for (size_t c = 0; c < nodes_.size(); ++c)
      if (!answers_[c]) all.push_back(nodes_[c]);
    return all;
  }
  std::vector<double> finished_scores;
  std::vector<std::pair<double, size_t>> open;  // (bound, hypothesis)
  for (size_t h = 0; h < paths_.size(); ++h) {
    // A bound changes only when one of the hypothesis's cells was grounded since.
    if (bound_stale_[h]) {
      fill(h, 1.0, scratch_);
      bound_[h] = ranking_score(paths_[h], scratch_, cues_, options_);
      bound_stale_[h] = 0;
    }
    const double score = bound_[h];
    if (finished(h))
      finished_scores.push_back(score);
    else
      open.emplace_back(score, h);
  }
  double bar = -std::numeric_limits<double>::infinity();
  if (finished_scores.size() >= bar_rank_) {
    std::nth_element(finished_scores.begin(), finished_scores.begin() + (bar_rank_ - 1), finished_scores.end(),
                     std::greater<>());
    bar = finished_scores[bar_rank_ - 1];
  }
  std::erase_if(open, [bar](const auto& entry) { return entry.first < bar; });
  std::sort(open.begin(), open.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::vector<ViewpointId> round;
  std::vector<char> in_round(nodes_.size(), 0);
  const size_t round_nodes = static_cast<size_t>(std::max(1, options_.lazy_round_nodes));
  for (const auto& [bound, h] : open) {
    for (size_t c : path_columns_[h])
      if (!answers_[c] && !in_round[c]) {
        in_round[c] = 1;
        round.push_back(nodes_[c]);
      }
    if (round.size() >= round_nodes) break;
  }
  return round;
}

void GroundingSchedule::record(const std::vector<ViewpointId>& nodes, const GroundingMatrix& columns) {
  if (columns.size() != landmarks_)
    throw Error("grounding answered " + std::to_string(columns.size()) + " rows for " + std::to_string(landmarks_) +
                " landmarks");
  for (const auto& row : columns)
    if (row.size() != nodes.size())
      throw Error("grounding answered a row of " + std::to_string(row.size()) + " cells for " +
                  std::to_string(nodes.size()) + " nodes");
  for (size_t j = 0; j < nodes.size(); ++j) {
    const auto it = column_.find(nodes[j]);
    if (it == column_.end()) throw Error("grounding answered for node " + nodes[j] + ", which no hypothesis visits");
    auto& answer = answers_[it->second];
    if (answer) continue;
    answer.emplace(landmarks_);
    for (size_t i = 0; i < landmarks_; ++i) (*answer)[i] = columns[i][j];
    grounded_.push_back(nodes[j]);
    for (size_t h : hypotheses_of_column_[it->second]) {
      bound_stale_[h] = 1;
      missing_[h] -= static_cast<size_t>(std::count(path_columns_[h].begin(), path_columns_[h].end(), it->second));
    }
  }
}

std::vector<GroundingMatrix> GroundingSchedule::ranking_matrices() const {
  std::vector<GroundingMatrix> out(paths_.size());
  for (size_t h = 0; h < paths_.size(); ++h) fill(h, 1.0, out[h]);
  return out;
}

std::vector<GroundingMatrix> GroundingSchedule::result_matrices(const std::vector<size_t>& hypotheses) const {
  std::vector<GroundingMatrix> out(hypotheses.size());
  for (size_t i = 0; i < hypotheses.size(); ++i) {
    if (hypotheses[i] >= paths_.size())
      throw Error("result matrix of hypothesis " + std::to_string(hypotheses[i]) + " of " +
                  std::to_string(paths_.size()));
    fill(hypotheses[i], std::numeric_limits<double>::quiet_NaN(), out[i]);
  }
  return out;
}

std::vector<GroundingMatrix> GroundingSchedule::result_matrices() const {
  std::vector<size_t> all(paths_.size());
  std::iota(all.begin(), all.end(), 0);
  return result_matrices(all);
}

}  // namespace travel
