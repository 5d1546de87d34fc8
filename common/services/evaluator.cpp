#include "common/services/evaluator.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <optional>

#include "common/core/error.hpp"
#include "common/eval/run_files.hpp"
#include "common/eval/run_record.hpp"
#include "common/eval/summary.hpp"
#include "common/services/options_check.hpp"
#include "common/pipeline/episode_flow.hpp"
#include "common/net/service_error.hpp"
#include "common/net/status.hpp"
#include "common/services/codec.hpp"
#include "travel/v1/run.pb.h"

namespace travel::services {

namespace {

v1::EvaluatorReply ok_reply() {
  v1::EvaluatorReply reply;
  reply.mutable_status()->set_code(v1::STATUS_CODE_OK);
  return reply;
}

v1::EvaluatorReply error_reply(v1::StatusCode code, const std::string& message) {
  v1::EvaluatorReply reply;
  *reply.mutable_status() = net::make_status(code, message);
  return reply;
}

v1::EvaluatorReply record_reply(const RunRecord& record) {
  auto reply = ok_reply();
  reply.set_episode_error(record.error);
  reply.set_record(record.line);
  reply.set_prediction(record.prediction);
  return reply;
}

}  // namespace

std::string Evaluator::handle(std::string_view body) {
  std::lock_guard lock(mutex_);
  return handle_locked(body, nullptr);
}

std::vector<net::HandlerOutcome> Evaluator::handle_batch(const std::vector<std::string_view>& bodies) {
  std::lock_guard lock(mutex_);
  std::vector<net::HandlerOutcome> out(bodies.size());
  std::vector<std::string> unsynced_run(bodies.size());  // per body: the run whose record it wrote
  for (size_t i = 0; i < bodies.size(); ++i)
    out[i] = net::handle_one([&](std::string_view body) { return handle_locked(body, &unsynced_run[i]); }, bodies[i],
                             "evaluator");
  std::map<std::string, std::string> sync_failure;  // by run id; empty: synced
  for (const auto& run_id : unsynced_run) {
    if (run_id.empty() || sync_failure.count(run_id)) continue;
    const auto run = runs_.find(run_id);
    try {
      if (run != runs_.end()) run->second.results->sync();
      sync_failure[run_id] = "";
    } catch (const std::exception& e) {
      sync_failure[run_id] = e.what();
    }
  }
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (unsynced_run[i].empty() || sync_failure[unsynced_run[i]].empty()) continue;
    out[i] = {std::nullopt, error_reply(v1::STATUS_CODE_INTERNAL, sync_failure[unsynced_run[i]]).SerializeAsString()};
  }
  return out;
}

std::string Evaluator::handle_locked(std::string_view body, std::string* unsynced) {
  const auto message = parse_body<v1::EvaluatorMessage>(body);
  switch (message.kind_case()) {
    case v1::EvaluatorMessage::kOpenRun: return open_run(message.open_run());
    case v1::EvaluatorMessage::kResult: {
      auto it = runs_.find(message.run_id());
      if (it == runs_.end())
        return error_reply(v1::STATUS_CODE_NOT_FOUND, "run " + message.run_id() + " is not open").SerializeAsString();
      EpisodeResult result = evaluated_result(world_, method_, from_proto(message.result()));
      RunRecord record;
      try {
        record = make_run_record(world_, result, message.result().sequence());
      } catch (const std::exception& e) {
        throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, std::string("result refused: ") + e.what());
      }
      try {
        if (unsynced) {
          it->second.results->write(message.result());
          *unsynced = message.run_id();
        } else {
          it->second.results->append(message.result());
        }
      } catch (const std::exception& e) {
        return error_reply(v1::STATUS_CODE_INTERNAL, e.what()).SerializeAsString();
      }
      auto reply = record_reply(record);
      keep(it->second, message.result().sequence(), std::move(result));
      return reply.SerializeAsString();
    }
    case v1::EvaluatorMessage::kRecordOf: return record_of(message);
    case v1::EvaluatorMessage::kCloseRun: return close_run(message.close_run());
    default:
      throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "EvaluatorMessage carries nothing");
  }
}

std::string Evaluator::open_run(const v1::RunOptions& options) {
  if (runs_.count(options.run_id())) return ok_reply().SerializeAsString();  // a retried open
  // A restarted coordinator resumes a run closed here before it heard the answer: the close
  // it sends again gets that answer.
  if (options.finished_before() > 0 && closed_.count(options.run_id())) return ok_reply().SerializeAsString();
  forget_closed(options.run_id());  // the id is used again: a new run
  Run run;
  run.out_dir = options.out_dir();
  run.split = options.split();
  run.options = OptionEntries(options.method_options().begin(), options.method_options().end());
  if (!own_options_.empty() && !run.options.empty()) {
    try {
      const OptionEntries wanted = stage_options(run.options, "evaluator");
      require_same_options(options_digest(wanted), wanted, stage_options(own_options_, "evaluator"), who_);
    } catch (const net::ServiceError& e) {
      return error_reply(e.code(), e.what()).SerializeAsString();
    }
  }
  try {
    run.results = std::make_unique<ResultSpool>(journal_dir_, options.run_id());
  } catch (const std::exception& e) {
    return error_reply(v1::STATUS_CODE_INVALID_ARGUMENT, "run " + options.run_id() + ": " + e.what() +
                                                             " (services.journal_dir names a writable directory for it)")
        .SerializeAsString();
  }
  run.kept = std::make_unique<RunTally>(world_, method_);
  run.keeping = !run.results->resumed();  // what came before this process is only in the journal
  if (run.results->resumed())
    spdlog::info("run {}: resumed from {} ({} results)", options.run_id(), run.results->file().string(),
                 run.results->size());
  runs_[options.run_id()] = std::move(run);
  return ok_reply().SerializeAsString();
}

std::string Evaluator::record_of(const v1::EvaluatorMessage& message) const {
  const auto it = runs_.find(message.run_id());
  if (it == runs_.end())
    return error_reply(v1::STATUS_CODE_NOT_FOUND, "run " + message.run_id() + " is not open").SerializeAsString();
  const uint64_t sequence = message.record_of().sequence();
  auto stored = it->second.results->read(sequence);
  if (!stored)
    return error_reply(v1::STATUS_CODE_INVALID_ARGUMENT,
                       "run " + message.run_id() + " has no result of episode #" + std::to_string(sequence))
        .SerializeAsString();
  const EpisodeResult result = evaluated_result(world_, method_, from_proto(*stored));
  auto reply = record_reply(make_run_record(world_, result, sequence));
  reply.set_episode_id(result.episode.id);
  return reply.SerializeAsString();
}

std::string Evaluator::close_run(const v1::CloseRun& close) {
  if (const auto closed = closed_.find(close.run_id()); closed != closed_.end()) return closed->second;
  auto it = runs_.find(close.run_id());
  if (it == runs_.end())
    return error_reply(v1::STATUS_CODE_NOT_FOUND, "run " + close.run_id() + " is not open").SerializeAsString();
  Run& run = it->second;
  if (run.results->size() != close.episodes())
    return error_reply(v1::STATUS_CODE_INVALID_ARGUMENT, "run " + it->first + " closes with " +
                                                             std::to_string(close.episodes()) + " episodes but " +
                                                             std::to_string(run.results->size()) + " results arrived")
        .SerializeAsString();
  auto reply = ok_reply();
  Summary summary;
  try {
    auto [document, concluded] = conclude(it->first, run);
    summary = std::move(concluded);
    reply.set_summary_json(document.dump());
    reply.set_summary_md(summary_to_markdown(summary));
    run.results->remove();
  } catch (const std::exception& e) {
    reply = error_reply(v1::STATUS_CODE_INTERNAL, e.what());
  }
  reply.set_errors(static_cast<uint64_t>(summary.errors));
  spdlog::info("run {}: {} episodes, {} errors{}", it->first, summary.episodes, summary.errors,
               run.out_dir.empty() ? "" : " -> " + run.out_dir);
  std::string answer = reply.SerializeAsString();
  closed_[it->first] = answer;
  closed_order_.push_back(it->first);
  if (closed_order_.size() > 64) forget_closed(closed_order_.front());
  runs_.erase(it);
  return answer;
}

void Evaluator::forget_closed(const std::string& run_id) {
  closed_.erase(run_id);
  closed_order_.erase(std::remove(closed_order_.begin(), closed_order_.end(), run_id), closed_order_.end());
}

void Evaluator::keep(Run& run, uint64_t sequence, EpisodeResult&& result) const {
  if (!run.keeping) return;
  run.kept->add(sequence, std::move(result));
  if (run.kept->bytes() > kept_budget_) {
    run.keeping = false;
    run.kept->clear();
  }
}

// Summarised from what was kept, or else from the journal (one result in memory at a time
// besides its summary part), which also gives the run's files where the run asked for them.
std::pair<nlohmann::json, Summary> Evaluator::conclude(const std::string& run_id, const Run& run) const {
  std::optional<RunFiles> files;
  if (!run.out_dir.empty()) files.emplace(run.out_dir);
  RunTally from_journal(world_, method_);
  if (files || !run.keeping)
    run.results->for_each([&](v1::EpisodeResult&& message) {
      const uint64_t sequence = message.sequence();
      EpisodeResult result = evaluated_result(world_, method_, from_proto(message));
      if (files) files->add(make_run_record(world_, result, sequence));
      if (!run.keeping) from_journal.add(sequence, std::move(result));
    });
  const Summary summary = run.keeping ? run.kept->summary() : from_journal.summary();
  nlohmann::json fields = report_fields_;
  if (!run.options.empty()) fields.update(options_summary_fields(run.options));
  if (!run.split.empty()) fields["split"] = run.split;
  fields["mode"] = "services";
  fields["run_id"] = run_id;
  nlohmann::json document = summary_document(summary, fields);
  if (files) files->finish(document, summary_to_markdown(summary));
  return {std::move(document), summary};
}

}  // namespace travel::services
