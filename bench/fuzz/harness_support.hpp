#pragma once
// What every harness shares: quiet logs, the demo world's location, and the one rule of all
// of them: a decoder may answer bad bytes only with the exception type it documents (whose
// message names what is wrong); anything else escapes and libFuzzer reports it as a finding.
#include <spdlog/spdlog.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string_view>

namespace travel::fuzz {

inline std::string_view bytes(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

inline void quiet_logs() { spdlog::set_level(spdlog::level::off); }

// $TRAVEL_FUZZ_DEMO, else the demo world beside the sources (python3 tools/demo_world/make_demo_world.py data/demo).
inline std::filesystem::path demo_world() {
  if (const char* dir = std::getenv("TRAVEL_FUZZ_DEMO"); dir && *dir) return dir;
  return std::filesystem::path(TRAVEL_SOURCE_DIR) / "data" / "demo";
}

// An oracle check: a property the decoder promises about what it accepted.
#define TRAVEL_FUZZ_CHECK(condition) \
  do {                               \
    if (!(condition)) {              \
      std::fprintf(stderr, "fuzz check failed: %s (%s:%d)\n", #condition, __FILE__, __LINE__); \
      std::abort();                  \
    }                                \
  } while (false)

}  // namespace travel::fuzz

#include <vector>

namespace travel::fuzz {

// A byte string as a sequence of pieces (frames, messages): each a 2-byte little-endian length
// and that many bytes; a length past the end takes what is left. make_seeds writes this shape.
inline std::vector<std::string_view> split_pieces(std::string_view input) {
  std::vector<std::string_view> pieces;
  while (input.size() >= 2) {
    const size_t length = static_cast<uint8_t>(input[0]) | (static_cast<size_t>(static_cast<uint8_t>(input[1])) << 8);
    input.remove_prefix(2);
    const size_t take = length < input.size() ? length : input.size();
    pieces.push_back(input.substr(0, take));
    input.remove_prefix(take);
  }
  return pieces;
}

}  // namespace travel::fuzz
