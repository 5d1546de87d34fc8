#pragma once
// One turn of a chat request: text and JPEG images, in the order the model should see them.
#include <string>
#include <vector>

namespace travel::model {

struct ContentPart {
  enum class Kind { kText, kJpeg };
  Kind kind = Kind::kText;
  std::string data;  // the text, or the JPEG bytes

  static ContentPart text(std::string text) { return {Kind::kText, std::move(text)}; }
  static ContentPart jpeg(std::string bytes) { return {Kind::kJpeg, std::move(bytes)}; }
};

struct ChatMessage {
  std::string role;  // "system" | "user" | "assistant"
  std::vector<ContentPart> content;
};

using Conversation = std::vector<ChatMessage>;

}  // namespace travel::model
