#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace travel {

// Reads and parses a JSON file; a missing file or a syntax error throws travel::Error naming the
// file (and the byte offset for syntax errors).
nlohmann::json read_json_file(const std::filesystem::path& path);

// Parses JSON text; a syntax error throws travel::Error naming `source` and the byte offset.
nlohmann::json parse_json_text(std::string_view text, const std::string& source);

}  // namespace travel
