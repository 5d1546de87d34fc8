#pragma once
// The evaluator service: scores a run's episode results (in any order, each at most once by its
// sequence number) on the full navigation graph and answers each with its record (the
// episodes.jsonl line and predictions.json entry, common/eval/run_record.hpp), which the
// coordinator passes on to the run's client; when the run closes it answers with the summary
// (summary.json and summary.md), and writes the run's files on its own host too where the run
// asked for that (RunOptions.out_dir).
// Each result goes to the run's journal on disk (result_spool.hpp) before it is acknowledged:
// a killed evaluator loses nothing. What the summary reads of each result is kept in memory
// while it fits `kept_budget_bytes`; a run that outgrows the budget, or was resumed from its
// journal, is summarised from the journal at the close instead, so a run of any size costs the
// evaluator only an index of its sequence numbers.
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config/config.hpp"
#include "common/env/world.hpp"
#include "common/eval/run_tally.hpp"
#include "common/net/worker.hpp"
#include "common/pipeline/run_options.hpp"
#include "common/services/result_spool.hpp"
#include "travel/v1/run.pb.h"

namespace travel::services {

class Evaluator {
 public:
  // `report_fields` (run_summary_fields of the service config) go into every run's
  // summary.json, updated with the run's own options where it sent them.
  // Its runs' journals go into `journal_dir` (journal_dir_of(config)).
  static constexpr size_t kDefaultKeptBudgetBytes = size_t{16} << 20;
  Evaluator(const World& world, MethodOptions method, std::filesystem::path journal_dir,
            nlohmann::json report_fields = nlohmann::json::object(), size_t kept_budget_bytes = kDefaultKeptBudgetBytes)
      : world_(world), method_(method), journal_dir_(std::move(journal_dir)), report_fields_(std::move(report_fields)),
        kept_budget_(kept_budget_bytes) {}

  // A run whose options (RunOptions.method_options) disagree with these on what the evaluator
  // reads (stage_options(.., "evaluator")) is refused with FAILED_PRECONDITION; `who` names
  // this evaluator in the refusal. Unset: not checked.
  void check_options(OptionEntries own, std::string who) {
    own_options_ = std::move(own);
    who_ = std::move(who);
  }

  // One travel.v1.EvaluatorMessage in, one travel.v1.EvaluatorReply out.
  std::string handle(std::string_view body);
  // A batch of them, in order; the results among them are made durable with one disk sync per
  // run before any is acknowledged (a failed sync fails those results).
  std::vector<net::HandlerOutcome> handle_batch(const std::vector<std::string_view>& bodies);

 private:
  struct Run {
    std::string out_dir;  // empty: the client alone writes the run's files
    std::string split;
    OptionEntries options;  // the run's, as the coordinator sent them
    std::unique_ptr<ResultSpool> results;
    std::unique_ptr<RunTally> kept;  // every result's summary part while `keeping`
    bool keeping = true;             // false for good once over the budget, or resumed
  };
  void keep(Run& run, uint64_t sequence, EpisodeResult&& result) const;

  // A result's record is written but not synced when `unsynced` is given: the run id goes there.
  std::string handle_locked(std::string_view body, std::string* unsynced);
  std::string open_run(const v1::RunOptions& options);
  std::string record_of(const v1::EvaluatorMessage& message) const;
  std::string close_run(const v1::CloseRun& close);
  // The run's summary.json document and its summary; the run's files into its out_dir, if any.
  std::pair<nlohmann::json, Summary> conclude(const std::string& run_id, const Run& run) const;

  const World& world_;
  MethodOptions method_;
  std::filesystem::path journal_dir_;
  nlohmann::json report_fields_;
  size_t kept_budget_;
  OptionEntries own_options_;
  std::string who_;
  std::mutex mutex_;
  std::map<std::string, Run> runs_;
  void forget_closed(const std::string& run_id);

  // The close replies of the last runs closed: a close sent again (its first answer was lost)
  // gets the same answer; opening the id again makes it a new run.
  std::map<std::string, std::string> closed_;
  std::deque<std::string> closed_order_;
};

}  // namespace travel::services
