#pragma once
// The coordinator's journal of one run: its options, then one record per finished episode
// (sequence, id, error), each on disk before the client hears of it (common/core/append_log).
// A coordinator killed and started again reads it when the client opens the run again, and
// runs only the episodes it does not list.
//
//   {"journal":"travel-coordinator","version":1,"run_id":"r1","out_dir":"/abs/out","split":"val_seen"}
//   {"done":0,"id":"4332_0","error":""}
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/core/append_log.hpp"
#include "travel/v1/run.pb.h"

namespace travel::services {

struct FinishedEpisode {
  uint64_t sequence = 0;
  std::string episode_id;
  std::string error;  // empty: the episode has a result
};

// Where the journal of a run goes: <journal_dir>/<run id>.journal, or with no journal_dir
// <out_dir>/coordinator.journal.
std::filesystem::path run_journal_file(const std::filesystem::path& journal_dir, const v1::RunOptions& options);

class RunJournal {
 public:
  // Opens the journal at `file` for the run: one of the same run id is resumed (its records in
  // finished()), anything else there is replaced. Throws travel::Error naming the file.
  RunJournal(std::filesystem::path file, const v1::RunOptions& options);

  // The episodes the journal already listed when it was opened (the last record of a sequence).
  [[nodiscard]] const std::vector<FinishedEpisode>& finished() const { return finished_; }
  [[nodiscard]] bool resumed() const { return resumed_; }
  [[nodiscard]] const std::filesystem::path& file() const { return log_.file(); }
  // Torn or unreadable lines skipped when it was opened.
  [[nodiscard]] int skipped_lines() const { return skipped_; }

  void record(const FinishedEpisode& episode);
  // record() in two steps, so that the episodes finished together take one disk sync.
  void write(const FinishedEpisode& episode);
  void sync() { log_.sync(); }
  // The run is over (its report written): the journal goes.
  void remove() { log_.remove(); }

 private:
  static bool same_run(const std::filesystem::path& file, const v1::RunOptions& options);

  std::vector<FinishedEpisode> finished_;
  bool resumed_ = false;
  int skipped_ = 0;
  AppendLog log_;
};

}  // namespace travel::services
