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

// An integer field as an int; throws travel::Error naming `what` when the value is not an integer
// or out of int's range (nlohmann's get<int>() would wrap 4294967299 to 3, and 1e300 is
// undefined behaviour).
int json_int(const nlohmann::json& value, const std::string& what);

}  // namespace travel
