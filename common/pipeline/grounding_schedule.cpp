#include "common/pipeline/grounding_schedule.hpp"

#include <algorithm>
#include <limits>

#include "common/core/error.hpp"
#include "common/pipeline/ranking.hpp"

// How lazy grounding keeps the result exact.
//
// Without lazy evaluation the first round asks for every distinct node and there is no
// second. With it (MethodOptions::lazy_grounding), a hypothesis's upper bound is its ranking
// score with every cell not grounded yet set to 1, the most a cell can be (both rankings
// never decrease when a cell grows). The scores that decide the result are the best one
// (top_k: only the choice is read) or the keep_hypotheses-th best (all_nodes: the kept
// hypotheses are written with their scores); call it the bar. Each round takes the unfinished
// hypotheses whose bound still reaches the bar, best bound first (ties: lower index), and
// grounds their missing nodes until the round has lazy_round_nodes nodes; grounding stops
// when no unfinished hypothesis's bound reaches the bar (bound < bar, strictly). So every
// hypothesis that could tie is finished, and the choice, its tie breaks and the kept
// hypotheses with their scores are what grounding everything gives.
//
// A hypothesis left unfinished is ranked by its bound (below the bar, so never chosen or
// kept) and written with its cells not grounded as NaN (null in episodes.jsonl).
// Lazy evaluation is off for the combined ranking with a negative alignment or penultimate
// weight (the bound would not hold) and for the rating ranking (nothing is grounded).

namespace travel {

namespace {

bool bound_holds(const MethodOptions& options) {
  if (options.ranking == Ranking::kAlignment) return true;
  if (options.ranking == Ranking::kCombined) return options.weights.monotone_in_grounding();
  return false;
}

// Heap order of (bound, hypothesis): a higher bound first, ties to the lower index.
bool lower_priority(const std::pair<double, size_t>& a, const std::pair<double, size_t>& b) {
  return a.first != b.first ? a.first < b.first : a.second > b.second;
}

}  // namespace

GroundingSchedule::GroundingSchedule(const std::vector<Hypothesis>& hypotheses, size_t landmarks,
                                     const std::string& instruction, const MethodOptions& options)
    : GroundingSchedule(HypothesisTable::of(hypotheses), landmarks, instruction, options) {}

GroundingSchedule::GroundingSchedule(HypothesisTable hypotheses, size_t landmarks, const std::string& instruction,
                                     const MethodOptions& options)
    : table_(std::move(hypotheses)),
      paths_(table_.path_features()),
      landmarks_(landmarks),
      cues_(options.ranking == Ranking::kCombined ? read_cues(instruction) : InstructionCues{}),
      options_(options),
      lazy_(options.lazy_grounding && bound_holds(options)),
      bar_rank_(options.hypotheses == HypothesisMode::kAllNodes
                    ? static_cast<size_t>(std::max(1, options.keep_hypotheses))
                    : 1) {
  if (lazy_ && options.ranking == Ranking::kCombined && !options.length_prior)
    throw Error("combined ranking without a length prior (prepare_method was not called)");
  column_.reserve(table_.nodes.size());
  for (size_t c = 0; c < table_.nodes.size(); ++c) column_.emplace(table_.nodes[c], c);
  path_columns_.starts.reserve(table_.size() + 1);
  path_columns_.items.assign(table_.path_nodes.begin(), table_.path_nodes.end());
  for (size_t h = 0; h < table_.size(); ++h) path_columns_.starts.push_back(table_.path_end(h));
  answers_.assign(table_.nodes.size() * landmarks_, 0.0);
  answered_.assign(table_.nodes.size(), 0);
  // Each node's hypotheses, in order, each once: counted, then placed.
  std::vector<size_t> count(table_.nodes.size() + 1, 0), last(table_.nodes.size(), SIZE_MAX);
  missing_.resize(paths_.size());
  for (size_t h = 0; h < paths_.size(); ++h) {
    missing_[h] = path_columns_.size(h);
    for (auto c = path_columns_.begin(h); c != path_columns_.end(h); ++c)
      if (last[*c] != h) last[*c] = h, ++count[*c + 1];
  }
  for (size_t c = 0; c < table_.nodes.size(); ++c) count[c + 1] += count[c];
  hypotheses_of_column_.starts = count;
  hypotheses_of_column_.items.resize(count.back());
  std::fill(last.begin(), last.end(), SIZE_MAX);
  for (size_t h = 0; h < paths_.size(); ++h)
    for (auto c = path_columns_.begin(h); c != path_columns_.end(h); ++c)
      if (last[*c] != h) last[*c] = h, hypotheses_of_column_.items[count[*c]++] = h;
  bound_.assign(paths_.size(), 0.0);
  bound_stale_.assign(paths_.size(), 1);
  in_round_.assign(table_.nodes.size(), 0);
  for (size_t h = 0; h < paths_.size(); ++h) {  // every bound unknown yet: all at the top, by index
    if (finished(h))
      newly_finished_.push_back(h);
    else
      open_.emplace_back(std::numeric_limits<double>::infinity(), h);
  }
  std::make_heap(open_.begin(), open_.end(), lower_priority);
}

bool GroundingSchedule::finished(size_t h) const { return landmarks_ == 0 || missing_[h] == 0; }

void GroundingSchedule::fill(size_t h, double unknown, GroundingMatrix& out) const {
  const size_t* columns = path_columns_.begin(h);
  const size_t width = path_columns_.size(h);
  out.resize(landmarks_);
  for (auto& row : out) row.assign(width, unknown);
  for (size_t j = 0; j < width; ++j)
    if (answered_[columns[j]]) {
      const double* answer = answers_.data() + columns[j] * landmarks_;
      for (size_t i = 0; i < landmarks_; ++i) out[i][j] = answer[i];
    }
}

double GroundingSchedule::refresh_bound(size_t h) {
  fill(h, 1.0, scratch_);
  bound_[h] = ranking_score(paths_[h], scratch_, cues_, options_);
  bound_stale_[h] = 0;
  return bound_[h];
}

// The unfinished hypotheses wait in a heap keyed by their last bound. Grounding only lowers a
// bound, so a key is never below its hypothesis's bound: when the top is fresh it is the best
// bound of all (what sorting every refreshed bound would put first), and only hypotheses that
// come to the top are re-scored.
std::vector<ViewpointId> GroundingSchedule::next_round() {
  if (landmarks_ == 0 || table_.nodes.empty()) return {};
  if (!lazy_) {
    if (asked_everything_) return {};
    asked_everything_ = true;
    std::vector<ViewpointId> all;
    for (size_t c = 0; c < table_.nodes.size(); ++c)
      if (!answered_[c] && hypotheses_of_column_.size(c) > 0) all.push_back(table_.nodes[c]);  // on some path
    return all;
  }
  for (size_t h : newly_finished_) {  // the bar_rank_ best finished scores, the lowest on top
    best_finished_.push_back(refresh_bound(h));
    std::push_heap(best_finished_.begin(), best_finished_.end(), std::greater<>());
    if (best_finished_.size() > bar_rank_) {
      std::pop_heap(best_finished_.begin(), best_finished_.end(), std::greater<>());
      best_finished_.pop_back();
    }
  }
  newly_finished_.clear();
  for (size_t h : taken_)  // a round normally finishes what it took; if not, it waits again
    if (!finished(h)) {
      open_.emplace_back(bound_[h], h);
      std::push_heap(open_.begin(), open_.end(), lower_priority);
    }
  taken_.clear();
  const double bar =
      best_finished_.size() >= bar_rank_ ? best_finished_.front() : -std::numeric_limits<double>::infinity();

  std::vector<size_t> round;  // node indices
  const size_t round_nodes = static_cast<size_t>(std::max(1, options_.lazy_round_nodes));
  while (!open_.empty()) {
    const auto [key, h] = open_.front();
    std::pop_heap(open_.begin(), open_.end(), lower_priority);
    open_.pop_back();
    if (finished(h)) continue;  // finished by other rounds: its score is among best_finished_
    if (bound_stale_[h]) {
      open_.emplace_back(refresh_bound(h), h);
      std::push_heap(open_.begin(), open_.end(), lower_priority);
      continue;
    }
    if (key < bar) {  // the best bound left cannot reach the bar: it waits, unasked
      open_.emplace_back(key, h);
      std::push_heap(open_.begin(), open_.end(), lower_priority);
      break;
    }
    taken_.push_back(h);
    for (auto c = path_columns_.begin(h); c != path_columns_.end(h); ++c)
      if (!answered_[*c] && !in_round_[*c]) {
        in_round_[*c] = 1;
        round.push_back(*c);
      }
    if (round.size() >= round_nodes) break;
  }
  std::vector<ViewpointId> ids;
  ids.reserve(round.size());
  for (size_t c : round) {
    in_round_[c] = 0;
    ids.push_back(table_.nodes[c]);
  }
  return ids;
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
    const size_t c = it->second;
    if (answered_[c]) continue;
    answered_[c] = 1;
    for (size_t i = 0; i < landmarks_; ++i) answers_[c * landmarks_ + i] = columns[i][j];
    grounded_.push_back(nodes[j]);
    for (auto h = hypotheses_of_column_.begin(c); h != hypotheses_of_column_.end(c); ++h) {
      bound_stale_[*h] = 1;
      missing_[*h] -= static_cast<size_t>(std::count(path_columns_.begin(*h), path_columns_.end(*h), c));
      if (missing_[*h] == 0) newly_finished_.push_back(*h);
    }
  }
}

std::vector<GroundingMatrix> GroundingSchedule::ranking_matrices() const {
  std::vector<GroundingMatrix> out(paths_.size());
  for (size_t h = 0; h < paths_.size(); ++h) fill(h, 1.0, out[h]);
  return out;
}

std::vector<double> GroundingSchedule::ranking_cells() const {
  const size_t nodes = table_.nodes.size();
  std::vector<double> cells(landmarks_ * nodes, 1.0);
  for (size_t c = 0; c < nodes; ++c)
    if (answered_[c])
      for (size_t i = 0; i < landmarks_; ++i) cells[i * nodes + c] = answers_[c * landmarks_ + i];
  return cells;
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

}  // namespace travel
