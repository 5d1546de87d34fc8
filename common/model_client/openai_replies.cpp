#include "common/model_client/openai_replies.hpp"

#include "common/model_client/model_errors.hpp"

namespace travel::model {

nlohmann::json parse_reply_body(const std::string& body, const std::string& where) {
  nlohmann::json reply = nlohmann::json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (reply.is_discarded() || !reply.is_object())
    throw MalformedReply("model server " + where + ": reply is not a JSON object: " + body.substr(0, 200));
  return reply;
}

std::string chat_reply_text(const nlohmann::json& reply, const std::string& where) {
  const auto choices = reply.find("choices");
  if (choices == reply.end() || !choices->is_array() || choices->empty() || !(*choices)[0].is_object())
    throw MalformedReply("model server " + where + ": reply has no choices[0].message");
  const auto message = (*choices)[0].find("message");
  if (message == (*choices)[0].end() || !message->is_object())
    throw MalformedReply("model server " + where + ": reply has no choices[0].message object");
  const auto content = message->find("content");
  if (content != message->end() && content->is_string()) return content->get<std::string>();
  if (content != message->end() && content->is_array()) {  // some servers answer with parts, like the request
    std::string text;
    for (const auto& part : *content) {
      if (!part.is_object()) continue;
      const auto type = part.find("type");
      const auto part_text = part.find("text");
      if (type != part.end() && *type == "text" && part_text != part.end() && part_text->is_string())
        text += part_text->get<std::string>();
    }
    return text;
  }
  throw MalformedReply("model server " + where + ": choices[0].message.content is not text");
}

std::vector<float> embedding_reply_values(const nlohmann::json& reply, const std::string& where) {
  try {
    const auto& embedding = reply.at("data").at(0).at("embedding");
    std::vector<float> out = embedding.get<std::vector<float>>();
    if (out.empty()) throw MalformedReply("empty embedding");
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw MalformedReply("model server " + where + ": reply has no numeric data[0].embedding (" + e.what() + ")");
  }
}

}  // namespace travel::model
