#pragma once
// The JSON value a model was asked to answer with. Strict: the reply must be exactly one JSON
// value, optionally inside one Markdown code fence (```json ... ```), which chat models add
// unasked; prose around it makes the reply malformed.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace travel::model {

std::optional<nlohmann::json> parse_json_reply(const std::string& reply);

}  // namespace travel::model
