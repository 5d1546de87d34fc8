#include "common/services/evaluator.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <fstream>
#include <set>

#include "common/core/error.hpp"
#include "common/eval/observations_missing.hpp"
#include "common/services/options_check.hpp"
#include "common/eval/predictions.hpp"
#include "common/eval/report_writer.hpp"
#include "common/eval/result_json.hpp"
#include "common/eval/summary.hpp"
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

// What summarize() reads of a result, without the hypotheses, matrices and episode text that
// episodes.jsonl has already taken: the close keeps one of these per episode.
EpisodeResult summary_part(EpisodeResult&& r) {
  EpisodeResult slim;
  const int64_t cells = r.grounding_cells_naive(), nodes = r.grounding_nodes();
  slim.episode.id = std::move(r.episode.id);
  slim.episode.scan = std::move(r.episode.scan);
  if (!r.episode.reference.empty()) slim.episode.reference = {std::move(r.episode.reference.back())};
  slim.episode.has_reference = r.episode.has_reference;
  if (!r.landmarks.empty()) slim.landmarks = {std::move(r.landmarks.back())};
  slim.retrieved_last = std::move(r.retrieved_last);
  slim.error = std::move(r.error);
  slim.usage = std::move(r.usage);
  slim.usage.grounding_cells_naive = cells;
  slim.usage.grounding_nodes = nodes;
  slim.usage.grounding_counted = true;
  slim.repeat_metrics = std::move(r.repeat_metrics);
  slim.any_hypothesis_close = r.any_hypothesis_close;
  slim.reference_on_map = r.reference_on_map;
  return slim;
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
    case v1::EvaluatorMessage::kOpenRun: {
      const auto& options = message.open_run();
      if (options.out_dir().empty())
        return error_reply(v1::STATUS_CODE_INVALID_ARGUMENT, "run " + options.run_id() + " has no out_dir")
            .SerializeAsString();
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
        run.results = std::make_unique<ResultSpool>(run.out_dir, options.run_id());
      } catch (const std::exception& e) {
        return error_reply(v1::STATUS_CODE_INVALID_ARGUMENT, "run " + options.run_id() + ": " + e.what())
            .SerializeAsString();
      }
      run.keeping = !run.results->resumed();  // what came before this process is only in the journal
      if (run.results->resumed())
        spdlog::info("run {}: resumed from {} ({} results)", options.run_id(), run.results->file().string(),
                     run.results->size());
      runs_[options.run_id()] = std::move(run);
      return ok_reply().SerializeAsString();
    }
    case v1::EvaluatorMessage::kResult: {
      auto it = runs_.find(message.run_id());
      if (it == runs_.end())
        return error_reply(v1::STATUS_CODE_NOT_FOUND, "run " + message.run_id() + " is not open").SerializeAsString();
      EpisodeResult result = evaluated_result(world_, method_, from_proto(message.result()));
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
      auto reply = ok_reply();
      reply.set_episode_error(result.error);
      keep(it->second, message.result().sequence(), std::move(result));
      return reply.SerializeAsString();
    }
    case v1::EvaluatorMessage::kCloseRun: {
      if (const auto closed = closed_.find(message.close_run().run_id()); closed != closed_.end()) return closed->second;
      auto it = runs_.find(message.close_run().run_id());
      if (it == runs_.end())
        return error_reply(v1::STATUS_CODE_NOT_FOUND, "run " + message.close_run().run_id() + " is not open")
            .SerializeAsString();
      Run& run = it->second;
      if (run.results->size() != message.close_run().episodes())
        return error_reply(v1::STATUS_CODE_INVALID_ARGUMENT,
                           "run " + it->first + " closes with " + std::to_string(message.close_run().episodes()) +
                               " episodes but " + std::to_string(run.results->size()) + " results arrived")
            .SerializeAsString();
      auto reply = ok_reply();
      Summary summary;
      try {
        summary = write_run_report(it->first, run);
        run.results->remove();
      } catch (const std::exception& e) {
        reply = error_reply(v1::STATUS_CODE_INTERNAL, e.what());
      }
      reply.set_summary_json(summary_to_json(summary).dump());
      reply.set_errors(static_cast<uint64_t>(summary.errors));
      spdlog::info("run {}: {} episodes, {} errors -> {}", it->first, summary.episodes, summary.errors, run.out_dir);
      std::string answer = reply.SerializeAsString();
      closed_[it->first] = answer;
      closed_order_.push_back(it->first);
      if (closed_order_.size() > 64) forget_closed(closed_order_.front());
      runs_.erase(it);
      return answer;
    }
    default:
      throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "EvaluatorMessage carries nothing");
  }
}

void Evaluator::forget_closed(const std::string& run_id) {
  closed_.erase(run_id);
  closed_order_.erase(std::remove(closed_order_.begin(), closed_order_.end(), run_id), closed_order_.end());
}

void Evaluator::keep(Run& run, uint64_t sequence, EpisodeResult&& result) const {
  if (!run.keeping) return;
  KeptResult kept{result_to_json(result).dump(), summary_part(std::move(result))};
  const size_t bytes = kept.line.size() + sizeof(KeptResult);
  if (const auto earlier = run.kept.find(sequence); earlier != run.kept.end())  // the last record of a sequence wins
    run.kept_bytes -= earlier->second.line.size() + sizeof(KeptResult);
  if (run.kept_bytes + bytes > kept_budget_) {
    run.keeping = false;
    run.kept.clear();
    run.kept_bytes = 0;
    return;
  }
  run.kept[sequence] = std::move(kept);
  run.kept_bytes += bytes;
}

// episodes.jsonl goes into a temporary file that replaces the old one only when complete, from
// the lines kept or else streamed from the journal (one result in memory at a time); then
// summary.json and summary.md.
Summary Evaluator::write_run_report(const std::string& run_id, const Run& run) const {
  const std::filesystem::path out_dir = run.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw Error("could not create output directory " + out_dir.string() + ": " + ec.message());
  const auto partial = out_dir / "episodes.jsonl.partial";
  std::vector<EpisodeResult> summarized;
  summarized.reserve(run.results->size());
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("could not write " + partial.string() + ": is the output directory writable?");
    if (run.keeping && run.kept.size() == run.results->size()) {
      for (const auto& [sequence, kept] : run.kept) {
        out << kept.line << '\n';
        summarized.push_back(kept.summary);
      }
    } else {
      run.results->for_each([&](v1::EpisodeResult&& message) {
        EpisodeResult result = evaluated_result(world_, method_, from_proto(message));
        out << result_to_json(result).dump() << '\n';
        summarized.push_back(summary_part(std::move(result)));
      });
    }
    out.flush();
    if (!out) throw Error("could not write " + partial.string() + ": disk full?");
  }
  std::filesystem::rename(partial, out_dir / "episodes.jsonl", ec);
  if (ec) throw Error("could not move " + partial.string() + " to episodes.jsonl: " + ec.message());
  write_predictions(out_dir, world_);
  Summary summary = summarize(summarized, method_.repeats, method_.success_ndtw);
  std::set<std::string> scans;
  for (const auto& result : summarized) scans.insert(result.episode.scan);
  summary.observations_missing = find_observations_missing(world_, scans);
  summary.retrieval_precision = precision_of_results(world_, summarized);
  nlohmann::json fields = report_fields_;
  if (!run.options.empty()) fields.update(options_summary_fields(run.options));
  if (!run.split.empty()) fields["split"] = run.split;
  fields["mode"] = "services";
  fields["run_id"] = run_id;
  write_summary_files(out_dir, summary, fields);
  return summary;
}

}  // namespace travel::services
