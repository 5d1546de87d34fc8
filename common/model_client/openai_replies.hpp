#pragma once
// What OpenAiClient reads out of an OpenAI-compatible server's 2xx answer. `where` (the
// endpoint's URL) goes into every error; each shape mismatch throws MalformedReply.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace travel::model {

// The body as a JSON object.
nlohmann::json parse_reply_body(const std::string& body, const std::string& where);

// choices[0].message.content: a string, or the concatenated text of an array of parts.
std::string chat_reply_text(const nlohmann::json& reply, const std::string& where);

// data[0].embedding: a non-empty array of numbers.
std::vector<float> embedding_reply_values(const nlohmann::json& reply, const std::string& where);

}  // namespace travel::model
