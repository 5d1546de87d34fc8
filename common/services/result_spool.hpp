#pragma once
// The evaluator's journal of one run's results, in <journal_dir>/<run id>.evaluator.journal: each result as
// the coordinator sent it (a base64 travel.v1.EpisodeResult), on disk before the evaluator
// acknowledges it (common/core/append_log). The results are not kept in memory: the report is
// written from this file when the run closes, in sequence order, the last record of a sequence
// winning. An evaluator killed and started again reads the file back when the run is opened
// again.
//
//   {"journal":"travel-evaluator","version":1,"run_id":"r1"}
//   {"seq":0,"id":"4332_0","result":"CgQ..."}
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "common/core/append_log.hpp"
#include "travel/v1/pipeline.pb.h"

namespace travel::services {

class ResultSpool {
 public:
  // Opens the run's journal in `journal_dir`: a journal of the same run is resumed, anything
  // else there is replaced. Throws travel::Error naming the file.
  ResultSpool(const std::filesystem::path& journal_dir, const std::string& run_id);

  void append(const v1::EpisodeResult& result);
  // append() in two steps, so that a batch of results takes one disk sync (AppendLog::write).
  void write(const v1::EpisodeResult& result);
  void sync() { log_.sync(); }

  // Distinct sequence numbers recorded.
  [[nodiscard]] size_t size() const { return offsets_.size(); }
  [[nodiscard]] bool resumed() const { return resumed_; }
  [[nodiscard]] const std::filesystem::path& file() const { return log_.file(); }

  // Each sequence's last result, in sequence order, read back from the file one at a time.
  void for_each(const std::function<void(v1::EpisodeResult&&)>& visit) const;
  // The last result of one sequence; nullopt when it has none.
  [[nodiscard]] std::optional<v1::EpisodeResult> read(uint64_t sequence) const;

  // The report is written: the journal goes.
  void remove() { log_.remove(); }

 private:
  static bool same_run(const std::filesystem::path& file, const std::string& run_id);
  v1::EpisodeResult read_at(std::ifstream& in, uint64_t sequence, uint64_t offset) const;

  bool resumed_ = false;
  AppendLog log_;
  std::map<uint64_t, uint64_t> offsets_;  // sequence -> where its last record starts
  uint64_t end_ = 0;                      // where the next record will start
};

}  // namespace travel::services
