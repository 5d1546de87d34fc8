#include "common/services/evaluator.hpp"

#include <spdlog/spdlog.h>

#include "common/eval/report_writer.hpp"
#include "common/eval/summary.hpp"
#include "common/net/service_error.hpp"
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
  reply.mutable_status()->set_code(code);
  reply.mutable_status()->set_message(message);
  return reply;
}

}  // namespace

nlohmann::json Evaluator::report_fields(const Config& config) {
  return {{"map", config.map},
          {"seed", config.method.seed},
          {"top_k", config.method.top_k},
          {"hypotheses", to_string(config.method.hypotheses)},
          {"ranking", to_string(config.method.ranking)}};
}

namespace {

// A result comes from the network: one chosen index per repeat, each -1 or a hypothesis, as the
// summary reads them. Empty when it has that shape, else what is wrong with it.
std::string shape_problem(const EpisodeResult& r, int repeats) {
  if (r.chosen.size() != static_cast<size_t>(repeats))
    return "result has " + std::to_string(r.chosen.size()) + " chosen entries but the run has " +
           std::to_string(repeats) + " repeats";
  for (int c : r.chosen)
    if (c < -1 || c >= static_cast<int>(r.hypotheses.size()))
      return "result chooses hypothesis " + std::to_string(c) + " of " + std::to_string(r.hypotheses.size());
  return {};
}

}  // namespace

EpisodeResult Evaluator::evaluate(EpisodeResult result) const {
  // The checks the in-process pipeline makes before its first stage come first here too, so an
  // episode that fails them reads the same in both modes.
  try {
    const auto scene = world_.scene(result.episode.scan);
    validate_episode(*scene, result.episode);
    if (!result.ok()) return failed_result(result.episode, result.error);
    if (const std::string problem = shape_problem(result, method_.repeats); !problem.empty())
      return failed_result(result.episode, "episode " + result.episode.id + ": " + problem);
    evaluate_episode(*scene, method_, result);
    return result;
  } catch (const std::exception& e) {
    return failed_result(result.episode, e.what());
  }
}

std::string Evaluator::handle(std::string_view body) {
  const auto message = parse_body<v1::EvaluatorMessage>(body);
  std::lock_guard lock(mutex_);
  switch (message.kind_case()) {
    case v1::EvaluatorMessage::kOpenRun: {
      const auto& options = message.open_run();
      if (options.out_dir().empty())
        return error_reply(v1::STATUS_CODE_INVALID_ARGUMENT, "run " + options.run_id() + " has no out_dir")
            .SerializeAsString();
      Run& run = runs_[options.run_id()];  // idempotent: a retried open keeps the results
      run.out_dir = options.out_dir();
      run.split = options.split();
      return ok_reply().SerializeAsString();
    }
    case v1::EvaluatorMessage::kResult: {
      auto it = runs_.find(message.run_id());
      if (it == runs_.end())
        return error_reply(v1::STATUS_CODE_NOT_FOUND, "run " + message.run_id() + " is not open").SerializeAsString();
      EpisodeResult result = evaluate(from_proto(message.result()));
      auto reply = ok_reply();
      reply.set_episode_error(result.error);
      it->second.results[message.result().sequence()] = std::move(result);
      return reply.SerializeAsString();
    }
    case v1::EvaluatorMessage::kCloseRun: {
      auto it = runs_.find(message.close_run().run_id());
      if (it == runs_.end())
        return error_reply(v1::STATUS_CODE_NOT_FOUND, "run " + message.close_run().run_id() + " is not open")
            .SerializeAsString();
      Run& run = it->second;
      if (run.results.size() != message.close_run().episodes())
        return error_reply(v1::STATUS_CODE_INVALID_ARGUMENT,
                           "run " + it->first + " closes with " + std::to_string(message.close_run().episodes()) +
                               " episodes but " + std::to_string(run.results.size()) + " results arrived")
            .SerializeAsString();
      std::vector<EpisodeResult> results;
      results.reserve(run.results.size());
      for (auto& [sequence, r] : run.results) results.push_back(std::move(r));
      const Summary summary = summarize(results, method_.repeats, method_.success_ndtw);
      auto reply = ok_reply();
      try {
        nlohmann::json fields = report_fields_;
        if (!run.split.empty()) fields["split"] = run.split;
        fields["mode"] = "services";
        fields["run_id"] = it->first;
        write_report(run.out_dir, results, summary, fields);
      } catch (const std::exception& e) {
        reply = error_reply(v1::STATUS_CODE_INTERNAL, e.what());
      }
      reply.set_summary_json(summary_to_json(summary).dump());
      reply.set_errors(static_cast<uint64_t>(summary.errors));
      spdlog::info("run {}: {} episodes, {} errors -> {}", it->first, summary.episodes, summary.errors, run.out_dir);
      runs_.erase(it);
      return reply.SerializeAsString();
    }
    default:
      throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "EvaluatorMessage carries nothing");
  }
}

}  // namespace travel::services
