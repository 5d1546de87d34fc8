#include "common/model_client/json_reply.hpp"

namespace travel::model {

namespace {

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return {};
  return text.substr(begin, text.find_last_not_of(" \t\r\n") - begin + 1);
}

}  // namespace

std::optional<nlohmann::json> parse_json_reply(const std::string& reply) {
  std::string text = trim(reply);
  if (text.rfind("```", 0) == 0) {
    const auto first_line_end = text.find('\n');
    if (first_line_end == std::string::npos || text.size() < 6 || text.substr(text.size() - 3) != "```")
      return std::nullopt;
    text = trim(text.substr(first_line_end + 1, text.size() - 3 - (first_line_end + 1)));
  }
  nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) return std::nullopt;
  return value;
}

}  // namespace travel::model
