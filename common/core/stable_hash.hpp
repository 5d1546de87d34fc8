#pragma once
// Hashes that are the same on every build and host (std::hash is not): for seeds and for keys
// of what is stored on disk.
#include <cstddef>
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

// content_hash's role for keys over large byte strings (whole files: connectivity, observations,
// training episodes): a 128-bit hex digest of the parts in order, lengths mixed in, read eight
// bytes at a time in four independent lanes (~8x faster than content_hash's byte-serial FNV).
// Its digests are its own (not content_hash's); the same on every build, and on every host of
// one byte order.
std::string fast_content_hash(const std::vector<std::string_view>& parts);

// fast_content_hash of parts given one at a time (no list of them to build).
class FastContentHasher {
 public:
  FastContentHasher();
  void add(std::string_view part);
  std::string hex() const;  // of the parts so far

 private:
  void feed(std::string_view bytes);
  void block(const char* bytes);

  uint64_t lanes_[4];
  char pending_[32] = {};
  size_t filled_ = 0;
  uint64_t total_ = 0;
};

}  // namespace travel
