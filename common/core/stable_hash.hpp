#pragma once
// Hashes that are the same on every build and host (std::hash is not): for seeds and for keys
// of what is stored on disk.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace travel {

// FNV-1a, 64 bits.
uint64_t stable_hash(const std::string& text, uint64_t basis = 14695981039346656037ull);

// A 128-bit hex digest of the byte strings in order (two FNV-1a 64 passes with distinct
// offset bases, lengths mixed in).
std::string content_hash(const std::vector<std::string_view>& parts);

}  // namespace travel
