#include "common/core/json_file.hpp"

#include <fstream>

#include "common/core/error.hpp"

namespace travel {

nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("could not open " + path.string() + ": is the path valid?");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number like 1e400
    throw Error(path.string() + ": malformed JSON (" + e.what() + ")");
  }
}

nlohmann::json parse_json_text(std::string_view text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number like 1e400
    throw Error(source + ": malformed JSON (" + e.what() + ")");
  }
}

}  // namespace travel
