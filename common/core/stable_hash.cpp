#include "common/core/stable_hash.hpp"

#include <cstdio>

namespace travel {

namespace {

constexpr uint64_t kFnvPrime = 1099511628211ull;

// Both content_hash passes over the same bytes in one loop: two independent multiply chains.
void feed_both(std::string_view bytes, uint64_t& a, uint64_t& b) {
  for (unsigned char c : bytes) {
    a = (a ^ c) * kFnvPrime;
    b = (b ^ c) * kFnvPrime;
  }
}

}  // namespace

uint64_t stable_hash(const std::string& text, uint64_t basis) {
  uint64_t h = basis;
  for (unsigned char c : text) h = (h ^ c) * kFnvPrime;
  return h;
}

std::string content_hash(const std::vector<std::string_view>& parts) {
  uint64_t a = 14695981039346656037ull, b = 0x84222325cbf29ce4ull;
  for (const auto part : parts) {
    feed_both(std::to_string(part.size()) + ":", a, b);
    feed_both(part, a, b);
  }
  char hex[33];
  std::snprintf(hex, sizeof hex, "%016llx%016llx", static_cast<unsigned long long>(a), static_cast<unsigned long long>(b));
  return hex;
}

}  // namespace travel
