#pragma once
// Which nodes step 4 grounds, round by round. Each node is grounded at most once, with all
// landmarks, however many hypotheses share it. Lazily (MethodOptions::lazy_grounding), grounding
// stops once no unfinished hypothesis can reach the scores that decide the result, so the choice,
// its tie breaks and the kept hypotheses with their scores are what grounding everything gives;
// a hypothesis left unfinished is written with its cells not grounded as NaN.
#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/method/hypothesis_table.hpp"
#include "common/method/instruction_cues.hpp"
#include "common/method/method_options.hpp"

namespace travel {

class GroundingSchedule {
 public:
  // `hypotheses` is a table without a problem() (as of() and the codec's from_proto give).
  GroundingSchedule(HypothesisTable hypotheses, size_t landmarks, const std::string& instruction,
                    const MethodOptions& options);
  GroundingSchedule(const std::vector<Hypothesis>& hypotheses, size_t landmarks, const std::string& instruction,
                    const MethodOptions& options);
  // Not copyable: column_'s keys view the table's node strings (a move keeps them where they are).
  GroundingSchedule(const GroundingSchedule&) = delete;
  GroundingSchedule& operator=(const GroundingSchedule&) = delete;
  GroundingSchedule(GroundingSchedule&&) = default;
  GroundingSchedule& operator=(GroundingSchedule&&) = default;

  bool lazy() const { return lazy_; }
  size_t landmarks() const { return landmarks_; }
  const HypothesisTable& hypotheses() const { return table_; }
  // What the ranking reads of each hypothesis besides its matrix.
  const std::vector<PathFeatures>& paths() const { return paths_; }
  // The nodes to ground next, none of them grounded before; empty when grounding is done.
  std::vector<ViewpointId> next_round();
  // The grounder's answer for `nodes` (a round): landmarks x nodes.size(). Throws
  // travel::Error when its shape is wrong.
  void record(const std::vector<ViewpointId>& nodes, const GroundingMatrix& columns);

  // The nodes grounded so far, in the order they were asked for.
  const std::vector<ViewpointId>& grounded() const { return grounded_; }
  // Every hypothesis's matrix (landmarks x path nodes) with cells not grounded set to 1: what
  // the ranking scores (an unfinished hypothesis gets its bound).
  std::vector<GroundingMatrix> ranking_matrices() const;
  // The cells those matrices are made of, each node's once: landmark i at node c of
  // hypotheses().nodes at [i * nodes + c], 1 where not grounded.
  std::vector<double> ranking_cells() const;
  // The matrices of `hypotheses` (indices) with cells not grounded as NaN: what the result
  // carries.
  std::vector<GroundingMatrix> result_matrices(const std::vector<size_t>& hypotheses) const;

 private:
  void fill(size_t hypothesis, double unknown, GroundingMatrix& out) const;
  double refresh_bound(size_t hypothesis);
  bool finished(size_t hypothesis) const;

  HypothesisTable table_;
  std::vector<PathFeatures> paths_;  // per hypothesis
  size_t landmarks_;
  InstructionCues cues_;
  MethodOptions options_;
  bool lazy_;
  size_t bar_rank_;  // the bar is the bar_rank_-th best finished score (1 = the best)
  // A hypothesis's path (as node indices), or a node's hypotheses: all lists in one buffer.
  struct Lists {
    std::vector<size_t> starts{0};  // list i is items[starts[i], starts[i + 1])
    std::vector<size_t> items;
    size_t size(size_t i) const { return starts[i + 1] - starts[i]; }
    const size_t* begin(size_t i) const { return items.data() + starts[i]; }
    const size_t* end(size_t i) const { return items.data() + starts[i + 1]; }
  };

  std::unordered_map<std::string_view, size_t> column_;  // node (viewing table_.nodes) -> its index there
  Lists path_columns_;                                // per hypothesis, its path as node indices
  std::vector<double> answers_;                       // node c's cells at [c * landmarks_, ...)
  std::vector<char> answered_;                        // per node
  std::vector<ViewpointId> grounded_;
  bool asked_everything_ = false;
  Lists hypotheses_of_column_;                        // per node, the hypotheses visiting it
  std::vector<size_t> missing_;                       // per hypothesis, path cells not grounded
  std::vector<double> bound_;                              // per hypothesis, its last bound
  std::vector<char> bound_stale_;                          // per hypothesis, grounded since bound_
  GroundingMatrix scratch_;                                // next_round's bound matrices
  // Lazy rounds: the unfinished hypotheses as a heap of (bound when pushed, hypothesis); those
  // taken by the last round; those finished since the last round; the bar_rank_ best finished
  // scores (a min-heap).
  std::vector<std::pair<double, size_t>> open_;
  std::vector<size_t> taken_;
  std::vector<size_t> newly_finished_;
  std::vector<double> best_finished_;
  std::vector<char> in_round_;  // per node, while a round is planned
};

}  // namespace travel
