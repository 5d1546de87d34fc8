#pragma once
// Text that goes into a protobuf string field or a JSON document must be UTF-8: a proto3 string
// with invalid bytes does not parse on the other side, and nlohmann::json's dump() throws on
// one. Error messages can carry bytes from outside (a model server's reply, a file name), so
// they pass through here where they are made.
#include <string>
#include <string_view>

namespace travel {

// `text` with every byte that does not begin or continue a well-formed UTF-8 sequence (stray
// continuation bytes, sequences cut short, overlong forms, surrogates, code points past
// U+10FFFF) replaced by U+FFFD; unchanged, and not copied, when it is valid already.
std::string valid_utf8(std::string text);
bool is_valid_utf8(std::string_view text);

}  // namespace travel
