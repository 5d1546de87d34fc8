#pragma once
// The coordinator's journal of one run: its options, then one record per finished episode
// (sequence, id, error), each on disk before the client hears of it (common/core/append_log).
// A coordinator killed and started again reads it when the client opens the run again, and
// runs only the episodes it does not list.
//
//   {"journal":"travel-coordinator","version":1,"run_id":"r1","out_dir":"","split":"val_seen"}
//   {"done":0,"id":"4332_0","error":""}
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/config/config.hpp"
#include "common/core/append_log.hpp"
#include "travel/v1/run.pb.h"

namespace travel::services {

struct FinishedEpisode {
  uint64_t sequence = 0;
  std::string episode_id;
  std::string error;  // empty: the episode has a result
};

// Where the coordinator and the evaluator keep their runs' journals: services.journal_dir, or
// <cache_dir>/journals.
std::filesystem::path journal_dir_of(const Config& config);

// <journal_dir>/<run id>.<keeper>.journal, the id made a file name ('/' and the like as '_');
// `keeper` is "coordinator" or "evaluator".
std::filesystem::path journal_file(const std::filesystem::path& journal_dir, const std::string& run_id,
                                   const std::string& keeper);

class RunJournal {
 public:
  // Opens the journal at `file` for the run: one of the same run id is resumed (its records in
  // finished()), anything else there is replaced. Throws travel::Error naming the file.
  RunJournal(std::filesystem::path file, const v1::RunOptions& options);

  // The episodes the journal already listed when it was opened (the last record of a sequence).
  [[nodiscard]] const std::vector<FinishedEpisode>& finished() const { return finished_; }
  [[nodiscard]] bool resumed() const { return resumed_; }
  [[nodiscard]] const std::filesystem::path& file() const { return log_.file(); }

  // An episode's line; sync() then makes it durable, one disk sync for the episodes finished together.
  void write(const FinishedEpisode& episode);
  void sync() { log_.sync(); }
  // The run is over (its report written): the journal goes.
  void remove() { log_.remove(); }

 private:
  static bool same_run(const std::filesystem::path& file, const v1::RunOptions& options);

  std::vector<FinishedEpisode> finished_;
  bool resumed_ = false;
  AppendLog log_;
};

}  // namespace travel::services
