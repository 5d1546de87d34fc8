#pragma once
#include <filesystem>
#include <string>

namespace travel {

// A whole file's bytes; throws travel::Error naming the file when it cannot be opened or read.
std::string read_file_bytes(const std::filesystem::path& path);

}  // namespace travel
