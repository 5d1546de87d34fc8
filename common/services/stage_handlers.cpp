#include "common/services/stage_handlers.hpp"

#include <algorithm>
#include <cmath>

#include "common/core/error.hpp"
#include "common/model_client/model_errors.hpp"
#include "common/net/service_error.hpp"
#include "common/pipeline/episode_flow.hpp"
#include "common/pipeline/episode_meter.hpp"
#include "common/services/codec.hpp"
#include "travel/v1/pipeline.pb.h"
#include "common/pipeline/ranking.hpp"

namespace travel::services {

namespace {

// A request's tie-break repeats: each costs a chosen index in the reply, so a request may not ask
// for billions of them.
constexpr int kMaxRepeats = 1000;

MethodOptions with_repeats(MethodOptions options, int requested, const std::string& message) {
  if (requested > kMaxRepeats)
    throw Error(message + ".repeats " + std::to_string(requested) + " is more than " + std::to_string(kMaxRepeats));
  if (requested > 0) options.repeats = requested;
  return options;
}

// Runs the stage and turns the domain's travel::Error into an INVALID_ARGUMENT reply, or, when a
// model server could not be reached or kept refusing, UNAVAILABLE: the request was fine.
template <typename Request, typename Reply, typename Work>
net::RequestHandler handler(Work work) {
  return [work](std::string_view body) -> std::string {
    const Request request = parse_body<Request>(body);
    Reply reply;
    reply.mutable_header()->set_request_id(request.header().request_id());
    reply.mutable_header()->mutable_status()->set_code(v1::STATUS_CODE_OK);
    try {
      // The model calls this request makes, on this thread and those it starts, go back in
      // the reply for the coordinator to add into the episode's usage.
      EpisodeMeter meter;
      work(request, reply);
      if constexpr (requires { reply.mutable_usage(); }) to_proto(meter.usage(), reply.mutable_usage());
    } catch (const model::ServerError& e) {
      throw net::ServiceError(v1::STATUS_CODE_UNAVAILABLE, e.what());
    } catch (const Error& e) {
      throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, e.what());
    }
    return reply.SerializeAsString();
  };
}

}  // namespace

net::RequestHandler landmarks_handler(const LandmarkExtractor& extractor) {
  return handler<v1::LandmarksRequest, v1::LandmarksReply>(
      [&extractor](const v1::LandmarksRequest& request, v1::LandmarksReply& reply) {
        for (auto& l : extractor.extract(request.instruction())) reply.add_landmarks(std::move(l));
      });
}

net::RequestHandler retrieval_handler(const World& world, const Retriever& retriever, const RoomEvidence& rooms,
                                      const ObjectPointer* pointer) {
  return handler<v1::RetrievalRequest, v1::RetrievalReply>(
      [&world, &retriever, &rooms, pointer](const v1::RetrievalRequest& request, v1::RetrievalReply& reply) {
        if (!request.goal_room().empty() && !request.node_scores())
          throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "RetrievalRequest: goal_room needs node_scores");
        if (!std::isfinite(request.goal_room_weight()))
          throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "RetrievalRequest.goal_room_weight is not a number");
        if (!std::isfinite(request.goal_object_weight()))
          throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "RetrievalRequest.goal_object_weight is not a number");
        if (request.goal_object_weight() != 0 && (!request.node_scores() || request.target().empty()))
          throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT,
                                  "RetrievalRequest: goal_object_weight needs node_scores and a target");
        if (request.waypoints() != 0 && !request.node_scores())
          throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "RetrievalRequest: waypoints needs node_scores");
        if (request.waypoints() < 0)
          throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "RetrievalRequest.waypoints is negative");
        if (!request.goal_room().empty()) {
          try {
            room_kind_index(request.goal_room());
          } catch (const Error& e) {
            throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, std::string("RetrievalRequest.goal_room: ") + e.what());
          }
        }
        const auto scene = world.scene(request.scan());
        const RetrievalAnswer answer =
            retrieve_goals(*scene, retriever, &rooms, pointer, to_vector(request.landmarks()),
                           {request.k(), request.node_scores(), request.goal_room(), request.goal_room_weight(),
                            request.waypoints(), request.target(), request.goal_object_weight()});
        to_proto(answer.goals, reply.mutable_goals());
        for (double s : answer.node_scores) reply.add_node_scores(s);
        for (const auto& w : answer.waypoints) reply.add_waypoints(w);
        for (const auto& p : answer.pointed) {
          auto* out = reply.add_pointed();
          out->set_node(p.node);
          out->set_object(p.object);
        }
      });
}

net::RequestHandler paths_handler(const World& world, MethodOptions method) {
  return handler<v1::PathsRequest, v1::PathsReply>([&world, method](const v1::PathsRequest& request, v1::PathsReply& reply) {
    const auto scene = world.scene(request.scan());
    const auto& map = scene->planning_map();
    if (request.node_scores_size() > 0 && request.node_scores_size() != map.size())
      throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT,
                              "PathsRequest: " + std::to_string(request.node_scores_size()) + " node scores for the " +
                                  std::to_string(map.size()) + " nodes of the planning map of " + request.scan());
    if (request.node_scores_size() > 0 && method.hypotheses != HypothesisMode::kAllNodes)
      throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT,
                              "PathsRequest: node scores plan all_nodes hypotheses; this paths worker plans top_k");
    if (request.waypoints_size() > 0 && request.node_scores_size() == 0)
      throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "PathsRequest: waypoints need node_scores");
    for (const auto& w : request.waypoints())
      if (!map.contains(w))
        throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT,
                                "PathsRequest: waypoint '" + w + "' is not on the planning map of " + request.scan());
    PathsAsk ask{request.start(), request.heading(), {}, to_vector(request.node_scores()),
                 static_cast<size_t>(std::max(0, request.landmark_count())), to_vector(request.waypoints())};
    if (ask.node_scores.empty()) ask.goals = from_proto(request.goals());
    const HypothesisPlan plan = plan_paths(map, ask, method);
    to_proto(plan.table, reply.mutable_hypotheses());
    reply.set_problem(plan.problem);
    reply.set_kept_short(plan.kept_short);
  });
}

net::RequestHandler grounding_handler(const World& world, const Grounder& grounder) {
  return handler<v1::GroundingRequest, v1::GroundingReply>(
      [&world, &grounder](const v1::GroundingRequest& request, v1::GroundingReply& reply) {
        const auto scene = world.scene(request.scan());
        to_proto(grounder.ground(*scene, to_vector(request.landmarks()), to_vector(request.nodes())),
                 reply.mutable_matrix());
      });
}

net::RequestHandler alignment_handler(MethodOptions defaults) {
  return handler<v1::AlignmentRequest, v1::AlignmentReply>(
      [defaults](const v1::AlignmentRequest& request, v1::AlignmentReply& reply) {
        MethodOptions options = with_repeats(defaults, request.repeats(), "AlignmentRequest");
        options.seed = request.seed();
        const RankingInputs inputs = from_proto(request);
        const Alignment a = rank_hypotheses(inputs.paths, inputs.matrices, request.instruction(), options,
                                            request.header().episode_id());
        for (double s : a.scores) reply.add_scores(s);
        for (int c : a.chosen) reply.add_chosen(c);
      });
}

net::RequestHandler rating_handler(const World& world, const PathRater& rater, MethodOptions defaults) {
  return handler<v1::RatingRequest, v1::RatingReply>(
      [&world, &rater, defaults](const v1::RatingRequest& request, v1::RatingReply& reply) {
        MethodOptions options = with_repeats(defaults, request.repeats(), "RatingRequest");
        options.seed = request.seed();
        const auto scene = world.scene(request.scan());
        Episode episode;
        episode.id = request.header().episode_id();
        episode.scan = request.scan();
        episode.instruction = request.instruction();
        const Alignment a = rate_hypotheses(*scene, rater, episode, to_vector(request.landmarks()),
                                            from_proto(request.hypotheses()), options);
        for (double s : a.scores) reply.add_scores(s);
        for (int c : a.chosen) reply.add_chosen(c);
      });
}

}  // namespace travel::services
