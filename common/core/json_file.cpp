#include "common/core/json_file.hpp"

#include <fstream>
#include <limits>

#include "common/core/error.hpp"

namespace travel {

namespace {

// "<source>: malformed JSON (...)", and where the parser ran out of text (a file cut mid-entry,
// whatever token it was cut in) a plain word that says so.
std::string malformed(const std::string& source, const nlohmann::json::exception& e, std::uintmax_t size) {
  std::string message = source + ": malformed JSON (" + e.what() + ")";
  if (const auto* parse = dynamic_cast<const nlohmann::json::parse_error*>(&e); parse && parse->byte >= size)
    message += ": the text ends before the JSON does (cut short?)";
  return message;
}

}  // namespace

nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("could not open " + path.string() + ": is the path valid?");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number like 1e400
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    throw Error(malformed(path.string(), e, ec ? std::numeric_limits<std::uintmax_t>::max() : size));
  }
}

nlohmann::json parse_json_text(std::string_view text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number like 1e400
    throw Error(malformed(source, e, text.size()));
  }
}

int json_int(const nlohmann::json& value, const std::string& what) {
  if (value.is_number_integer()) {
    if (value.is_number_unsigned()) {
      if (value.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<int>::max())) return value.get<int>();
    } else if (const auto v = value.get<int64_t>(); v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()) {
      return static_cast<int>(v);
    }
  }
  throw Error(what + " must be an integer of at most 10 digits, not " + value.dump().substr(0, 40));
}

}  // namespace travel
