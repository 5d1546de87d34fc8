// Model-server replies: the HTTP body of a 2xx answer as OpenAiClient reads it
// (parse_reply_body, chat_reply_text, embedding_reply_values), and the chat content as each
// model backend reads it (parse_json_reply; the LLM landmark list, the VLM yes/no column, the
// VLM path rating). Every input is tried both as a whole HTTP body and as bare chat content.
// Bad input: model::MalformedReply from the client, nullopt from the backends' parsers.
#include <cmath>
#include <string>

#include "bench/fuzz/harness_support.hpp"
#include "common/model_client/json_reply.hpp"
#include "common/model_client/model_errors.hpp"
#include "common/model_client/openai_replies.hpp"
#include "common/backends/llm_landmark_extractor.hpp"
#include "common/backends/vlm_grounder.hpp"
#include "common/backends/vlm_path_rater.hpp"

namespace {

void parse_content(const std::string& content) {
  (void)travel::model::parse_json_reply(content);
  if (const auto landmarks = travel::LlmLandmarkExtractor::parse_reply(content)) {
    TRAVEL_FUZZ_CHECK(!landmarks->empty());
    for (const auto& l : *landmarks) {
      TRAVEL_FUZZ_CHECK(!l.empty());
      TRAVEL_FUZZ_CHECK(l.front() != ' ' && l.back() != ' ');
    }
  }
  for (size_t count : {size_t{1}, size_t{3}}) {
    if (const auto column = travel::VlmGrounder::parse_reply(content, count)) {
      TRAVEL_FUZZ_CHECK(column->size() == count);
      for (double v : *column) TRAVEL_FUZZ_CHECK(v == 0.0 || v == 1.0);
    }
  }
  if (const auto rating = travel::VlmPathRater::parse_reply(content)) {
    TRAVEL_FUZZ_CHECK(*rating >= 1 && *rating <= 5);
    // The rating is the integer the model wrote, not a wrapped-around one.
    auto value = *travel::model::parse_json_reply(content);
    if (value.is_object()) value = value["rating"];
    TRAVEL_FUZZ_CHECK(value == static_cast<int>(*rating));
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  travel::fuzz::quiet_logs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string body(travel::fuzz::bytes(data, size));
  parse_content(body);
  try {
    const nlohmann::json reply = travel::model::parse_reply_body(body, "http://fuzz/v1");
    TRAVEL_FUZZ_CHECK(reply.is_object());
    try {
      parse_content(travel::model::chat_reply_text(reply, "http://fuzz/v1/chat/completions"));
    } catch (const travel::model::MalformedReply&) {
    }
    try {
      const auto embedding = travel::model::embedding_reply_values(reply, "http://fuzz/v1/embeddings");
      TRAVEL_FUZZ_CHECK(!embedding.empty());
    } catch (const travel::model::MalformedReply&) {
    }
  } catch (const travel::model::MalformedReply&) {
  }
  return 0;
}
