#pragma once
// A run's summary, gathered one scored episode at a time: of each result it keeps only what
// summarize() reads (no hypotheses, matrices or episode text), the last of a sequence winning.
// The same in this process and in the evaluator service, so both summaries are the same.
#include <cstdint>
#include <map>

#include <nlohmann/json.hpp>

#include "common/domain/episode_result.hpp"
#include "common/env/world.hpp"
#include "common/eval/summary.hpp"
#include "common/method/method_options.hpp"

namespace travel {

class RunTally {
 public:
  RunTally(const World& world, const MethodOptions& method)
      : world_(world), repeats_(method.repeats), success_ndtw_(method.success_ndtw) {}

  void add(uint64_t sequence, EpisodeResult&& evaluated);
  // About what the kept results cost in memory.
  [[nodiscard]] size_t bytes() const { return bytes_; }
  void clear();

  // summarize() over what was added, in sequence order, with the scans' observations missing
  // and the retrieval precision (the data root's objects).
  [[nodiscard]] Summary summary() const;

 private:
  const World& world_;
  int repeats_;
  double success_ndtw_;
  std::map<uint64_t, EpisodeResult> kept_;
  size_t bytes_ = 0;
};

// summary.json's document: the summary and, beside it, the run's fields.
nlohmann::json summary_document(const Summary& summary, const nlohmann::json& fields);

}  // namespace travel
