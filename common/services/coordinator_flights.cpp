// The coordinator's episodes: what each flow needs next, as a request to its stage service, and its answer (coordinator_impl.hpp).
#include <spdlog/spdlog.h>

#include "common/services/coordinator_impl.hpp"
#include "common/services/codec.hpp"
#include "common/services/stage_handlers.hpp"

namespace travel::services {

void Coordinator::Impl::admit() {
  bool admitted = true;
  while (admitted && static_cast<int>(flights_.size()) < options_.window) {
    admitted = false;
    for (auto& [id, run] : runs_) {
      if (!run.open || run.queued.empty() || static_cast<int>(flights_.size()) >= options_.window) continue;
      auto [sequence, episode] = std::move(run.queued.front());
      run.queued.pop_front();
      start(run, sequence, std::move(episode));
      admitted = true;
    }
  }
}

void Coordinator::Impl::start(Run& run, uint64_t sequence, Episode episode) {
  const uint64_t id = next_flight_++;
  flights_.emplace(id, Flight{run.id, sequence, EpisodeFlow(std::move(episode), options_.method), {}, 0});
  if (const auto refused = run.refused.find(sequence); refused != run.refused.end()) {
    const std::string why = refused->second;
    run.refused.erase(refused);
    return fail(id, why);  // an error record, without asking any stage
  }
  request_next(id);
}

void Coordinator::Impl::request_next(uint64_t id) {
  const EpisodeFlow& flow = flights_.at(id).flow;
  switch (flow.step()) {
    case EpisodeFlow::Step::kLandmarks: {
      v1::LandmarksRequest request;
      fill_header(request.mutable_header(), id, kLandmarksService);
      request.set_instruction(flow.episode().instruction);
      return send_step(Step::kLandmarks, id, kLandmarksService, request.SerializeAsString());
    }
    case EpisodeFlow::Step::kRetrieval: {
      const RetrievalAsk ask = flow.retrieval_ask();
      v1::RetrievalRequest request;
      fill_header(request.mutable_header(), id, kRetrievalService);
      request.set_scan(flow.episode().scan);
      for (const auto& l : flow.landmarks()) request.add_landmarks(l);
      request.set_k(ask.k);
      request.set_node_scores(ask.node_scores);
      request.set_goal_room(ask.goal_room);
      request.set_goal_room_weight(ask.goal_room_weight);
      request.set_waypoints(ask.waypoints);
      request.set_target(ask.target);
      request.set_goal_object_weight(ask.goal_object_weight);
      return send_step(Step::kRetrieval, id, kRetrievalService, request.SerializeAsString());
    }
    case EpisodeFlow::Step::kPaths: {
      const PathsAsk& ask = flow.paths_ask();
      v1::PathsRequest request;
      fill_header(request.mutable_header(), id, kPathsService);
      request.set_scan(flow.episode().scan);
      request.set_start(ask.start);
      request.mutable_node_scores()->Add(ask.node_scores.begin(), ask.node_scores.end());
      to_proto(ask.goals, request.mutable_goals());
      request.set_landmark_count(static_cast<int>(ask.landmark_count));
      request.set_heading(ask.heading);
      for (const auto& w : ask.waypoints) request.add_waypoints(w);
      return send_step(Step::kPaths, id, kPathsService, request.SerializeAsString());
    }
    case EpisodeFlow::Step::kGrounding: return request_grounding_round(id);
    case EpisodeFlow::Step::kRanking: {
      v1::AlignmentRequest request;
      fill_header(request.mutable_header(), id, kAlignmentService);
      to_proto(flow.schedule(), &request);
      request.set_repeats(options_.method.repeats);
      request.set_seed(options_.method.seed);
      if (options_.method.ranking == Ranking::kCombined) request.set_instruction(flow.episode().instruction);
      return send_step(Step::kRanking, id, kAlignmentService, request.SerializeAsString());
    }
    case EpisodeFlow::Step::kRating: {
      v1::RatingRequest request;
      fill_header(request.mutable_header(), id, kRatingService);
      request.set_scan(flow.episode().scan);
      request.set_instruction(flow.episode().instruction);
      for (const auto& l : flow.landmarks()) request.add_landmarks(l);
      to_proto(flow.hypotheses(), request.mutable_hypotheses());
      request.set_repeats(options_.method.repeats);
      request.set_seed(options_.method.seed);
      return send_step(Step::kRating, id, kRatingService, request.SerializeAsString());
    }
    case EpisodeFlow::Step::kEvaluation: return evaluate(id);
  }
}

template <typename Header>
void Coordinator::Impl::fill_header(Header* header, uint64_t flight, const std::string& what) {
  header->set_request_id(std::to_string(flight) + "/" + what + "/" + std::to_string(next_request_++));
  header->set_episode_id(flights_.at(flight).flow.episode().id);
  if (options_.retry.deadline.count() > 0) header->set_deadline_unix_ms(unix_ms_now() + options_.retry.deadline.count());
  if (const auto stage = stage_options_.find(what); stage != stage_options_.end()) {
    header->set_options_digest(stage->second.digest);
    *header->mutable_options() = stage->second.entries;
  }
}

void Coordinator::Impl::handle_reply(net::Reply& reply) {
  auto it = tasks_.find(reply.id);
  if (it == tasks_.end()) return;
  const Task task = std::move(it->second);
  tasks_.erase(it);
  if (task.call == RunCall::kCapacity) return on_capacity(task.run_id, reply);
  release(task.service);
  if (task.call == RunCall::kOpenRun || task.call == RunCall::kCloseRun) return handle_run_reply(task, reply);
  if (task.call == RunCall::kReopenRun) return handle_reopened(task, reply);
  if (task.call == RunCall::kRecordOf) return handle_record_of(task.run_id, task.offset, reply);
  if (!flights_.count(task.flight)) return;
  if (task.step == Step::kEvaluation) return handle_evaluated(task.flight, reply);
  if (!reply.ok()) {
    return fail(task.flight, reply.service + " service failed: " + v1::StatusCode_Name(reply.status.code()) + ": " +
                                 reply.status.message());
  }
  try {
    switch (task.step) {
      case Step::kLandmarks: return on_landmarks(task.flight, parse_body<v1::LandmarksReply>(reply.body));
      case Step::kRetrieval: return on_retrieval(task.flight, parse_body<v1::RetrievalReply>(reply.body));
      case Step::kPaths: return on_paths(task.flight, parse_body<v1::PathsReply>(reply.body));
      case Step::kGrounding:
        return on_grounding(task.flight, task.offset, parse_body<v1::GroundingReply>(reply.body));
      case Step::kRanking: return on_alignment(task.flight, parse_body<v1::AlignmentReply>(reply.body));
      case Step::kRating: return on_rating(task.flight, parse_body<v1::RatingReply>(reply.body));
      default: return;
    }
  } catch (const std::exception& e) {
    fail(task.flight, reply.service + " service reply unusable: " + e.what());
  }
}

void Coordinator::Impl::on_landmarks(uint64_t id, const v1::LandmarksReply& reply) {
  EpisodeFlow& flow = flights_.at(id).flow;
  flow.add_usage(from_proto(reply.usage()));
  flow.take_landmarks(to_vector(reply.landmarks()));
  request_next(id);
}

void Coordinator::Impl::on_retrieval(uint64_t id, v1::RetrievalReply reply) {
  EpisodeFlow& flow = flights_.at(id).flow;
  flow.add_usage(from_proto(reply.usage()));
  std::vector<PointedObject> pointed;
  pointed.reserve(static_cast<size_t>(reply.pointed_size()));
  for (const auto& p : reply.pointed()) pointed.push_back({p.node(), p.object()});
  flow.take_retrieval(
      {from_proto(reply.goals()), to_vector(reply.node_scores()), to_vector(reply.waypoints()), std::move(pointed)});
  request_next(id);
}

void Coordinator::Impl::on_paths(uint64_t id, v1::PathsReply&& reply) {
  flights_.at(id).flow.take_paths(
      {from_proto(std::move(*reply.mutable_hypotheses())), reply.problem(), reply.kept_short()});
  request_next(id);
}

void Coordinator::Impl::request_grounding_round(uint64_t id) {
  Flight& f = flights_.at(id);
  const auto& round = f.flow.grounding_round();
  const auto& landmarks = f.flow.landmarks();
  f.round_matrix.assign(landmarks.size(), std::vector<double>(round.size(), 0.0));
  const size_t batch = static_cast<size_t>(std::max(1, options_.grounding_batch_nodes));
  for (size_t offset = 0; offset < round.size(); offset += batch) {
    v1::GroundingRequest request;
    fill_header(request.mutable_header(), id, kGroundingService);
    request.set_scan(f.flow.episode().scan);
    for (const auto& l : landmarks) request.add_landmarks(l);
    for (size_t j = offset; j < std::min(round.size(), offset + batch); ++j) request.add_nodes(round[j]);
    ++f.batches_pending;
    send_step(Step::kGrounding, id, kGroundingService, request.SerializeAsString(), offset);
  }
}

void Coordinator::Impl::on_grounding(uint64_t id, size_t offset, const v1::GroundingReply& reply) {
  Flight& f = flights_.at(id);
  f.flow.add_usage(from_proto(reply.usage()));
  const GroundingMatrix part = from_proto(reply.matrix());
  const size_t landmarks = f.flow.landmarks().size();
  const size_t width =
      std::min(f.flow.grounding_round().size() - offset, static_cast<size_t>(std::max(1, options_.grounding_batch_nodes)));
  if (part.size() != landmarks)
    return fail(id, "grounding service replied with " + std::to_string(part.size()) + " rows for " +
                        std::to_string(landmarks) + " landmarks");
  for (size_t i = 0; i < part.size(); ++i) {
    if (part[i].size() != width) return fail(id, "grounding service replied with a row of the wrong width");
    for (size_t j = 0; j < width; ++j) f.round_matrix[i][offset + j] = part[i][j];
  }
  if (--f.batches_pending > 0) return;
  f.flow.take_grounding(f.round_matrix);
  request_next(id);
}

void Coordinator::Impl::on_alignment(uint64_t id, const v1::AlignmentReply& reply) {
  flights_.at(id).flow.take_ranking({to_vector(reply.scores()), to_vector(reply.chosen())});
  evaluate(id);
}

void Coordinator::Impl::on_rating(uint64_t id, const v1::RatingReply& reply) {
  EpisodeFlow& flow = flights_.at(id).flow;
  flow.add_usage(from_proto(reply.usage()));
  flow.take_ranking({to_vector(reply.scores()), to_vector(reply.chosen())});
  evaluate(id);
}

void Coordinator::Impl::fail(uint64_t id, const std::string& why) {
  flights_.at(id).flow.fail(why);
  // Later replies of this episode's other requests find no task and are ignored; its requests
  // still waiting for room are dropped.
  std::vector<std::string> released;
  for (auto it = tasks_.begin(); it != tasks_.end();)
    if (it->second.flight == id && it->second.call == RunCall::kNone && it->second.step != Step::kEvaluation) {
      client_.cancel(it->first);
      released.push_back(it->second.service);
      it = tasks_.erase(it);
    } else {
      ++it;
    }
  for (auto& [service, load] : load_)
    std::erase_if(load.waiting, [id](const Outgoing& o) {
      return o.task.flight == id && o.task.call == RunCall::kNone && o.task.step != Step::kEvaluation;
    });
  for (const auto& service : released) release(service);
  evaluate(id);
}

void Coordinator::Impl::evaluate(uint64_t id) {
  Flight& f = flights_.at(id);
  v1::EvaluatorMessage message;
  message.set_run_id(f.run_id);
  *message.mutable_result() = to_proto(f.flow.result(), f.sequence);
  send_step(Step::kEvaluation, id, kEvaluatorService, message.SerializeAsString());
}

}  // namespace travel::services
