#include "common/core/stable_hash.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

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

constexpr size_t kBlock = 32;
constexpr uint64_t kPrime1 = 0x9E3779B185EBCA87ull, kPrime2 = 0xC2B2AE3D27D4EB4Full;

uint64_t rotl(uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }

uint64_t avalanche(uint64_t x) {  // MurmurHash3's 64-bit finaliser
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  return x ^ (x >> 33);
}

std::string hex_digest(uint64_t a, uint64_t b) {
  char hex[33];
  std::snprintf(hex, sizeof hex, "%016llx%016llx", static_cast<unsigned long long>(a), static_cast<unsigned long long>(b));
  return hex;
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
  return hex_digest(a, b);
}

// Four lanes, each taking one 8-byte word of every 32-byte block (multiply-rotate rounds with
// xxHash64's primes); the stream's tail waits in pending_, zero-padded by hex().
FastContentHasher::FastContentHasher() : lanes_{kPrime1 + kPrime2, kPrime2, 0, 0 - kPrime1} {}

void FastContentHasher::block(const char* bytes) {
  for (int i = 0; i < 4; ++i) {
    uint64_t word;
    std::memcpy(&word, bytes + 8 * i, sizeof word);
    lanes_[i] = rotl(lanes_[i] + word * kPrime2, 31) * kPrime1;
  }
}

void FastContentHasher::feed(std::string_view bytes) {
  total_ += bytes.size();
  if (filled_ > 0) {
    const size_t take = std::min(bytes.size(), kBlock - filled_);
    std::memcpy(pending_ + filled_, bytes.data(), take);
    filled_ += take;
    bytes.remove_prefix(take);
    if (filled_ < kBlock) return;
    block(pending_);
    filled_ = 0;
  }
  for (; bytes.size() >= kBlock; bytes.remove_prefix(kBlock)) block(bytes.data());
  std::memcpy(pending_, bytes.data(), bytes.size());
  filled_ = bytes.size();
}

void FastContentHasher::add(std::string_view part) {
  const uint64_t length = part.size();
  feed(std::string_view(reinterpret_cast<const char*>(&length), sizeof length));
  feed(part);
}

std::string FastContentHasher::hex() const {
  FastContentHasher last = *this;
  if (last.filled_ > 0) {
    std::memset(last.pending_ + last.filled_, 0, kBlock - last.filled_);
    last.block(last.pending_);
  }
  const uint64_t* l = last.lanes_;
  const uint64_t a = avalanche(rotl(l[0], 1) + rotl(l[1], 7) + rotl(l[2], 12) + rotl(l[3], 18) + total_);
  const uint64_t b = avalanche((l[0] ^ rotl(l[2], 29)) * kPrime2 + (l[1] ^ rotl(l[3], 33)) + ~total_);
  return hex_digest(a, b);
}

std::string fast_content_hash(const std::vector<std::string_view>& parts) {
  FastContentHasher hasher;
  for (const auto part : parts) hasher.add(part);
  return hasher.hex();
}

}  // namespace travel
