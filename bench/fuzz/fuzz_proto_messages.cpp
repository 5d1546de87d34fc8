// The protobuf bodies the processes parse from the network (parse_body<Message>) and the codec
// that turns them into domain types (from_proto). The first byte picks the message type (the
// order of kMessages below), the rest is the body. Bad input: net::ServiceError(INVALID_ARGUMENT).
#include <functional>
#include <string>

#include "bench/fuzz/harness_support.hpp"
#include "common/net/service_error.hpp"
#include "common/services/codec.hpp"
#include "travel/v1/pipeline.pb.h"
#include "travel/v1/run.pb.h"

namespace {

namespace v1 = travel::v1;
using travel::services::from_proto;
using travel::services::parse_body;

template <typename Message>
void decode(std::string_view body, const std::function<void(const Message&)>& use = {}) {
  const Message message = parse_body<Message>(body);
  if (use) use(message);
  // What decodes must encode again and decode to the same message.
  const Message again = parse_body<Message>(message.SerializeAsString());
  TRAVEL_FUZZ_CHECK(again.ByteSizeLong() == message.ByteSizeLong());
}

void usage(const v1::EpisodeResult::Usage& m) { (void)from_proto(m); }

const std::vector<std::function<void(std::string_view)>> kMessages = {
    [](auto b) { decode<v1::Status>(b); },
    [](auto b) { decode<v1::LandmarksRequest>(b); },
    [](auto b) { decode<v1::LandmarksReply>(b, [](const auto& m) { usage(m.usage()); }); },
    [](auto b) { decode<v1::RetrievalRequest>(b); },
    [](auto b) { decode<v1::RetrievalReply>(b, [](const auto& m) { (void)from_proto(m.goals()); usage(m.usage()); }); },
    [](auto b) { decode<v1::PathsRequest>(b, [](const auto& m) { (void)from_proto(m.goals()); }); },
    [](auto b) { decode<v1::PathsReply>(b, [](const auto& m) { (void)from_proto(v1::HypothesisTable(m.hypotheses())); }); },
    [](auto b) { decode<v1::GroundingRequest>(b); },
    [](auto b) { decode<v1::GroundingReply>(b, [](const auto& m) { (void)from_proto(m.matrix()); usage(m.usage()); }); },
    [](auto b) {
      decode<v1::AlignmentRequest>(b, [](const auto& m) { (void)from_proto(m); });
    },
    [](auto b) { decode<v1::AlignmentReply>(b); },
    [](auto b) { decode<v1::RatingRequest>(b, [](const auto& m) { (void)from_proto(m.hypotheses()); }); },
    [](auto b) { decode<v1::RatingReply>(b, [](const auto& m) { usage(m.usage()); }); },
    [](auto b) {
      decode<v1::ClientMessage>(b, [](const auto& m) {
        for (const auto& e : m.episodes().episodes()) (void)from_proto(e);
      });
    },
    [](auto b) { decode<v1::CoordinatorMessage>(b); },
    [](auto b) {
      decode<v1::EvaluatorMessage>(b, [](const auto& m) {
        const auto result = from_proto(m.result());
        // Domain -> message -> domain keeps what the evaluator reads.
        const auto back = from_proto(travel::services::to_proto(result, m.result().sequence()));
        TRAVEL_FUZZ_CHECK(back.episode.id == result.episode.id && back.grounding.size() == result.grounding.size() &&
                          back.chosen == result.chosen && back.hypotheses.size() == result.hypotheses.size());
      });
    },
    [](auto b) { decode<v1::EvaluatorReply>(b); },
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  travel::fuzz::quiet_logs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  try {
    kMessages[data[0] % kMessages.size()](travel::fuzz::bytes(data + 1, size - 1));
  } catch (const travel::net::ServiceError&) {
  }
  return 0;
}
