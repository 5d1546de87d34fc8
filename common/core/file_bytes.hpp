#pragma once
#include <filesystem>
#include <string>

namespace travel {

// A whole file's bytes; throws travel::Error naming the file when it cannot be opened or read.
std::string read_file_bytes(const std::filesystem::path& path);
// The same into `bytes`, reusing its capacity: a caller reading many files through one buffer
// (kept thread_local) touches fresh memory only when a file is larger than any before.
void read_file_bytes(const std::filesystem::path& path, std::string& bytes);

}  // namespace travel
