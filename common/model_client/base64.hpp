#pragma once
// Standard base64 (RFC 4648, with padding): images travel inside JSON as data: URLs.
#include <optional>
#include <string>
#include <string_view>

namespace travel::model {

std::string base64_encode(std::string_view bytes);
// The bytes of `text`; nothing when it is not padded standard base64.
std::optional<std::string> base64_decode(std::string_view text);

}  // namespace travel::model
