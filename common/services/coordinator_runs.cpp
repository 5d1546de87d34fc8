// The coordinator's runs: each run's lifecycle, its journal and the evaluator (coordinator_impl.hpp).
#include <spdlog/spdlog.h>

#include "common/services/coordinator_impl.hpp"
#include "common/net/status.hpp"
#include "common/services/codec.hpp"

namespace travel::services {

void Coordinator::Impl::open_run(const std::string& client, const v1::RunOptions& options) {
  const std::string& id = options.run_id();
  if (id.empty()) return reject(client, "run id is empty");
  if (auto it = runs_.find(id); it != runs_.end()) {
    Run& run = it->second;
    if (run.options.out_dir() != options.out_dir())
      return reject(client, "run id '" + id + "' is already in use (with out_dir " + run.options.out_dir() + ")");
    run.client = client;
    spdlog::info("run {} opened again by client {} ({} episodes finished)", id, hex(client), run.finished);
    if (run.open) accept(run);  // else the evaluator's answer accepts it
    return;
  }
  Run run;
  run.id = id;
  run.client = client;
  run.options = options;
  try {
    run.journal = std::make_unique<RunJournal>(journal_file(options_.journal_dir, id, "coordinator"), options);
  } catch (const std::exception& e) {
    return reject(client, "run " + id + " cannot keep its journal: " + e.what() +
                              " (services.journal_dir names a writable directory for it)");
  }
  for (const auto& f : run.journal->finished()) {
    mark_done(run, f.sequence, f.error);
    run.sequence_of_id.emplace(f.episode_id, f.sequence);
  }
  run.resumed = run.finished;
  // What the evaluator writes into summary.json: this coordinator's options are the run's.
  run.options.mutable_method_options()->insert(options_.run_options.begin(), options_.run_options.end());
  if (run.journal->resumed())
    spdlog::info("run {} resumed from {}: {} episodes finished ({} in error)", id, run.journal->file().string(),
                 run.finished, run.errors);
  run.options.set_finished_before(run.finished);
  v1::EvaluatorMessage open;
  *open.mutable_open_run() = run.options;
  runs_[id] = std::move(run);
  send_call(RunCall::kOpenRun, id, open.SerializeAsString());
  spdlog::info("run {} opened by client {}", id, hex(client));
}

void Coordinator::Impl::receive_episodes(Run& run, const v1::EpisodeBatch& batch) {
  const uint64_t first = batch.has_first_sequence() ? batch.first_sequence() : run.next_sequence;
  uint64_t dropped = 0;
  for (int i = 0; i < batch.episodes_size(); ++i) {
    const uint64_t sequence = first + static_cast<uint64_t>(i);
    if (run.is_done(sequence)) {  // its record is the evaluator's
      ask_record_of(run, sequence);
      continue;
    }
    if (run.unfinished.count(sequence)) continue;  // sent again while it runs
    if (static_cast<int>(run.unfinished.size()) >= options_.window) {
      ++dropped;
      continue;
    }
    run.unfinished.insert(sequence);
    const auto [taken, fresh] = run.options.repeated_ids()
                                    ? std::pair{run.sequence_of_id.end(), true}
                                    : run.sequence_of_id.emplace(batch.episodes(i).id(), sequence);
    if (!fresh && taken->second != sequence) {
      // The same id at another position: not run a second time, but an error record of its
      // own, so that the client's count and the evaluator's agree and nothing goes missing.
      const std::string why = "episode id '" + batch.episodes(i).id() + "' was already submitted to run " + run.id +
                              " (as episode #" + std::to_string(taken->second) + "); not run twice";
      spdlog::warn("run {}: episode #{}: {}", run.id, sequence, why);
      run.refused.emplace(sequence, why);
    }
    run.queued.emplace_back(sequence, from_proto(batch.episodes(i)));
  }
  run.next_sequence = std::max(run.next_sequence, first + static_cast<uint64_t>(batch.episodes_size()));
  if (dropped > 0) {
    spdlog::warn("run {}: {} episodes beyond its window of {} unfinished ones dropped", run.id, dropped,
                 options_.window);
    reject(run.client, "run " + run.id + ": " + std::to_string(dropped) + " episodes beyond the window of " +
                           std::to_string(options_.window) + " unfinished ones were dropped: send them again later");
  }
}

void Coordinator::Impl::mark_done(Run& run, uint64_t sequence, const std::string& error) {
  if (run.is_done(sequence)) return;
  if (sequence >= run.done.size()) run.done.resize(std::max<size_t>(sequence + 1, run.done.size() * 2), false);
  run.done[sequence] = true;
  run.finished++;
  if (!error.empty()) {
    run.errors++;
    run.errors_of[sequence] = error;
  }
}

void Coordinator::Impl::handle_evaluated(uint64_t id, const net::Reply& reply) {
  auto run_it = runs_.find(flights_.at(id).run_id);
  if (run_it == runs_.end()) {
    flights_.erase(id);
    return;
  }
  Run& run = run_it->second;
  v1::EvaluatorReply evaluated;
  if (evaluator_silent(reply)) {
    spdlog::warn("run {}: the evaluator did not record episode {} ({}); sending it again", run.id,
                 flights_.at(id).flow.episode().id, reply.status.message());
    return evaluate(id);
  }
  std::string error, record, prediction;
  if (!reply.ok())
    error = "evaluator failed to record the result: " + reply.status.message();
  else if (!evaluated.ParseFromString(reply.body))
    error = "evaluator reply does not parse";
  else if (evaluated.status().code() == v1::STATUS_CODE_NOT_FOUND) {
    run.awaiting_reopen.push_back(id);  // a restarted evaluator: it reads the run back when opened
    return reopen(run);
  } else if (evaluated.status().code() != v1::STATUS_CODE_OK)
    error = "evaluator failed to record the result: " + evaluated.status().message();
  else {
    error = evaluated.episode_error();
    record = std::move(*evaluated.mutable_record());
    prediction = std::move(*evaluated.mutable_prediction());
  }
  Flight flight = std::move(flights_.at(id));
  flights_.erase(id);
  try {
    run.journal->write({flight.sequence, flight.flow.episode().id, error});
  } catch (const std::exception& e) {
    spdlog::error("run {}: {}: episode {} would run again after a restart", run.id, e.what(), flight.flow.episode().id);
  }
  run.unfinished.erase(flight.sequence);
  mark_done(run, flight.sequence, error);
  finished_.push_back({run.id, {flight.sequence, flight.flow.episode().id, error}, std::move(record),
                       std::move(prediction)});
  maybe_close(run);
}

void Coordinator::Impl::announce_finished() {
  if (finished_.empty()) return;
  std::set<std::string> synced;
  for (const auto& finished : finished_) {
    const auto& run_id = finished.run_id;
    const auto run = runs_.find(run_id);
    if (run == runs_.end() || !synced.insert(run_id).second) continue;
    try {
      run->second.journal->sync();
    } catch (const std::exception& e) {
      spdlog::error("run {}: {}: its last episodes would run again after a restart", run_id, e.what());
    }
  }
  for (const auto& finished : std::exchange(finished_, {})) {
    const auto run = runs_.find(finished.run_id);
    if (run != runs_.end()) episode_done(run->second, finished);
  }
}

void Coordinator::Impl::ask_record_of(const Run& run, uint64_t sequence) {
  v1::EvaluatorMessage ask;
  ask.set_run_id(run.id);
  ask.mutable_record_of()->set_sequence(sequence);
  send_call(RunCall::kRecordOf, run.id, ask.SerializeAsString(), sequence);
}

void Coordinator::Impl::handle_record_of(const std::string& run_id, uint64_t sequence, const net::Reply& reply) {
  auto it = runs_.find(run_id);
  if (it == runs_.end()) return;
  Run& run = it->second;
  if (evaluator_silent(reply)) return ask_record_of(run, sequence);
  v1::EvaluatorReply evaluated;
  const bool parsed = reply.ok() && evaluated.ParseFromString(reply.body);
  if (parsed && evaluated.status().code() == v1::STATUS_CODE_NOT_FOUND) {
    run.records_awaiting_reopen.push_back(sequence);
    return reopen(run);
  }
  const auto error = run.errors_of.find(sequence);
  Finished finished{run.id, {sequence, evaluated.episode_id(), error == run.errors_of.end() ? "" : error->second}, {}, {}};
  if (parsed && evaluated.status().code() == v1::STATUS_CODE_OK) {
    finished.record = std::move(*evaluated.mutable_record());
    finished.prediction = std::move(*evaluated.mutable_prediction());
  } else {
    const std::string why = !reply.ok() ? reply.status.message() : evaluated.status().message();
    spdlog::error("run {}: no record of episode #{} finished before: {}", run.id, sequence, why);
    if (finished.episode.error.empty()) finished.episode.error = "its record is lost: " + why;
  }
  episode_done(run, finished);
}

bool Coordinator::Impl::evaluator_silent(const net::Reply& reply) {
  return reply.status.code() == v1::STATUS_CODE_DEADLINE_EXCEEDED ||
         reply.status.code() == v1::STATUS_CODE_UNAVAILABLE;
}

void Coordinator::Impl::reopen(Run& run) {
  if (run.reopening) return;
  run.reopening = true;
  spdlog::warn("run {}: the evaluator does not have it open (restarted?); opening it again", run.id);
  v1::EvaluatorMessage open;
  *open.mutable_open_run() = run.options;
  send_call(RunCall::kReopenRun, run.id, open.SerializeAsString());
}

void Coordinator::Impl::handle_reopened(const Task& task, const net::Reply& reply) {
  auto it = runs_.find(task.run_id);
  if (it == runs_.end()) return;
  Run& run = it->second;
  v1::EvaluatorReply evaluator;
  if (evaluator_silent(reply)) {
    run.reopening = false;
    return reopen(run);
  }
  const bool ok = reply.ok() && evaluator.ParseFromString(reply.body) && evaluator.status().code() == v1::STATUS_CODE_OK;
  run.reopening = false;
  if (!ok) {
    const std::string why = !reply.ok() ? reply.status.message() : evaluator.status().message();
    spdlog::error("run {}: the evaluator did not open it again: {}", run.id, why);
    return finish_run(it, false, "evaluator did not open the run again: " + why);
  }
  for (uint64_t flight : std::exchange(run.awaiting_reopen, {}))
    if (flights_.count(flight)) evaluate(flight);
  for (uint64_t sequence : std::exchange(run.records_awaiting_reopen, {})) ask_record_of(run, sequence);
  maybe_close(run);
}

void Coordinator::Impl::maybe_close(Run& run) {
  if (!run.closing || run.close_sent || run.reopening || run.finished < run.expected || !run.unfinished.empty())
    return;
  run.close_sent = true;
  v1::EvaluatorMessage close;
  close.mutable_close_run()->set_run_id(run.id);
  close.mutable_close_run()->set_episodes(run.finished);
  send_call(RunCall::kCloseRun, run.id, close.SerializeAsString());
}

void Coordinator::Impl::handle_run_reply(const Task& task, const net::Reply& reply) {
  auto it = runs_.find(task.run_id);
  if (it == runs_.end()) return;
  Run& run = it->second;
  if (evaluator_silent(reply)) {
    spdlog::warn("run {}: the evaluator did not answer the {} ({}); sending it again", run.id,
                 task.call == RunCall::kOpenRun ? "open" : "close", reply.status.message());
    if (task.call == RunCall::kCloseRun) run.close_sent = false;
    if (task.call == RunCall::kOpenRun) {
      v1::EvaluatorMessage open;
      *open.mutable_open_run() = run.options;
      send_call(RunCall::kOpenRun, run.id, open.SerializeAsString());
    }
    return maybe_close(run);
  }
  v1::EvaluatorReply evaluator;
  const bool parsed = reply.ok() && evaluator.ParseFromString(reply.body);
  const bool ok = parsed && evaluator.status().code() == v1::STATUS_CODE_OK;
  const std::string why = !reply.ok() ? reply.status.message() : evaluator.status().message();
  if (task.call == RunCall::kOpenRun) {
    if (!ok) {
      reject(run.client, "evaluator did not open run " + run.id + ": " + why);
      runs_.erase(it);
      return;
    }
    run.open = true;
    accept(run);
    return;
  }
  if (parsed && evaluator.status().code() == v1::STATUS_CODE_NOT_FOUND) {
    run.close_sent = false;  // a restarted evaluator: open it again, then close
    return reopen(run);
  }
  finish_run(it, ok, ok ? "" : "evaluator could not conclude the run: " + why, evaluator.summary_json(),
             evaluator.summary_md());
}

void Coordinator::Impl::finish_run(std::map<std::string, Run>::iterator it, bool ok, const std::string& why,
                const std::string& summary_json, const std::string& summary_md) {
  Run& run = it->second;
  v1::CoordinatorMessage out;
  auto* finished = out.mutable_run_finished();
  finished->set_run_id(run.id);
  finished->set_episodes(run.finished);
  finished->set_errors(run.errors);
  finished->set_out_dir(run.options.out_dir());
  finished->set_summary_json(summary_json);
  finished->set_summary_md(summary_md);
  finished->set_stage_requests(run.stage_requests);
  *finished->mutable_status() = net::make_status(ok ? v1::STATUS_CODE_OK : v1::STATUS_CODE_INTERNAL, why);
  reply_to(run.client, out);
  if (ok) run.journal->remove();
  spdlog::info("run {} finished: {} episodes ({} from its journal), {} errors, {} stage requests", run.id,
               run.finished, run.resumed, run.errors, run.stage_requests);
  runs_.erase(it);
}

}  // namespace travel::services
