#pragma once
// The one writer of a run's files in OUT, wherever its records were made: episodes.jsonl and
// predictions.json in sequence order from the records as they come (in any order: those ahead
// of a gap wait in memory), then summary.json and summary.md. Each file is written under a
// .partial name and takes its own name only when whole; nothing is read back.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "common/eval/run_record.hpp"

namespace travel {

class RunFiles {
 public:
  // Creates OUT; throws travel::Error naming it when it cannot be written.
  explicit RunFiles(std::filesystem::path out_dir);

  // A record of a sequence already added is a repeat and ignored.
  void add(RunRecord record);
  [[nodiscard]] uint64_t added() const { return added_; }

  // The files are completed (records past a gap, which only a malformed run has, still in
  // sequence order) and summary.json (the document as given) and summary.md written.
  void finish(const nlohmann::json& summary, const std::string& summary_md);

  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }

 private:
  void write_ready();

  std::filesystem::path dir_;
  std::ofstream episodes_, predictions_;
  std::map<uint64_t, RunRecord> waiting_;  // ahead of next_
  uint64_t next_ = 0;                      // the next sequence to write
  uint64_t added_ = 0;                     // distinct sequences added
  uint64_t written_ = 0;                   // entries in predictions.json so far
};

}  // namespace travel
