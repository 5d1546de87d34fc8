#pragma once
// The evaluator service: collects a run's episode results (in any order, each at most once
// by its sequence number), computes their metrics on the full navigation graph and, when the
// run closes, writes the same episodes.jsonl, summary.json and summary.md as `travel run`.
// Each result goes to the run's journal on disk (result_spool.hpp) before it is acknowledged:
// a killed evaluator loses nothing. Its report line is also made on arrival and kept in memory
// while the run's lines fit `kept_budget_bytes`, so the close only writes them out; a run that
// outgrows the budget, or was resumed from its journal, is written from the journal at the
// close instead, so a run of any size costs the evaluator only an index of its sequence numbers.
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config/config.hpp"
#include "common/net/worker.hpp"
#include "common/env/world.hpp"
#include "common/eval/summary.hpp"
#include "common/pipeline/episode_result.hpp"
#include "common/pipeline/run_options.hpp"
#include "common/services/result_spool.hpp"

namespace travel::services {

class Evaluator {
 public:
  // `report_fields` (run_summary_fields of the service config) go into every run's
  // summary.json, updated with the run's own options where it sent them.
  static constexpr size_t kDefaultKeptBudgetBytes = size_t{16} << 20;  // ~4,500 episodes of val seen
  Evaluator(const World& world, MethodOptions method, nlohmann::json report_fields = nlohmann::json::object(),
            size_t kept_budget_bytes = kDefaultKeptBudgetBytes)
      : world_(world), method_(method), report_fields_(std::move(report_fields)), kept_budget_(kept_budget_bytes) {}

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
  // A result as the report has it: its episodes.jsonl line and what the summary reads.
  struct KeptResult {
    std::string line;
    EpisodeResult summary;
  };
  struct Run {
    std::string out_dir;
    std::string split;
    OptionEntries options;  // the run's, as the coordinator sent them
    std::unique_ptr<ResultSpool> results;
    // Every result's, by sequence, while `keeping`; cleared for good once over the budget.
    std::map<uint64_t, KeptResult> kept;
    size_t kept_bytes = 0;
    bool keeping = true;
  };
  void keep(Run& run, uint64_t sequence, EpisodeResult&& result) const;

  // A result's record is written but not synced when `unsynced` is given: the run id goes there.
  std::string handle_locked(std::string_view body, std::string* unsynced);
  // Writes the run's episodes.jsonl, summary.json and summary.md from what it kept, or from
  // its journal.
  Summary write_run_report(const std::string& run_id, const Run& run) const;

  const World& world_;
  MethodOptions method_;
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
