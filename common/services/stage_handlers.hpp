#pragma once
// Each stage service's work, request body in, reply body out: the shared stage code behind a
// protobuf face. Bad bodies and bad requests throw net::ServiceError with INVALID_ARGUMENT.
#include <string>
#include <string_view>

#include "common/config/stage_services.hpp"
#include "common/env/world.hpp"
#include "common/net/worker.hpp"
#include "common/backends/backends.hpp"
#include "common/pipeline/ranking.hpp"

namespace travel::services {

net::RequestHandler landmarks_handler(const LandmarkExtractor& extractor);
// `pointer` (may be null: nothing pointed at) answers a request's target.
net::RequestHandler retrieval_handler(const World& world, const Retriever& retriever, const RoomEvidence& rooms,
                                      const ObjectPointer* pointer);
net::RequestHandler paths_handler(const World& world, MethodOptions method);
net::RequestHandler grounding_handler(const World& world, const Grounder& grounder);
// `defaults` must have been prepared (prepare_method) when its ranking needs a length prior.
net::RequestHandler alignment_handler(MethodOptions defaults);
// Approach II: the rater's 1-5 rating of each hypothesis, the best chosen (rate_hypotheses).
net::RequestHandler rating_handler(const World& world, const PathRater& rater, MethodOptions defaults);

}  // namespace travel::services
