#include "common/core/stable_hash.hpp"

#include <cstdio>

namespace travel {

uint64_t stable_hash(const std::string& text, uint64_t basis) {
  uint64_t h = basis;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string content_hash(const std::vector<std::string_view>& parts) {
  uint64_t a = 14695981039346656037ull, b = 0x84222325cbf29ce4ull;
  for (const auto part : parts) {
    const std::string bytes = std::to_string(part.size()) + ":" + std::string(part);
    a = stable_hash(bytes, a);
    b = stable_hash(bytes, b);
  }
  char hex[33];
  std::snprintf(hex, sizeof hex, "%016llx%016llx", static_cast<unsigned long long>(a), static_cast<unsigned long long>(b));
  return hex;
}

}  // namespace travel
