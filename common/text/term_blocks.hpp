#pragma once
// The vectors of a scene's terms as PhraseMatcher scores them (kLanes terms to a block,
// dimension-major; phrase_matcher.cpp), kept beside the term index: a process that finds them
// maps the file instead of averaging word vectors for every term into fresh memory, and the
// processes of a host share its pages.
//
//   <dir>/<scan>-<key>.blocks   key: a hash of the word vectors' identity, the dimension, the
//                               block width and every term's lemmas
//
// Layout: char[8] "TRVLBLK1", uint64 terms, uint64 floats, uint32 lanes, uint32 dim, then one
// byte per term (1: it has a vector), zeros up to a multiple of 64 bytes (the floats start on a
// cache line, as mapped), then the floats.
// Files are written under a temporary name and renamed, so a mapped file is never rewritten in
// place; one whose size or header disagrees with what is asked for is not used.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/core/mapped_file.hpp"

namespace travel {

class TermBlocks {
 public:
  struct Shape {
    uint64_t terms = 0, floats = 0;
    uint32_t lanes = 0, dim = 0;
  };
  // In memory, for the caller to fill (floats_to_fill() and has_vector_to_fill(), uninitialised).
  explicit TermBlocks(const Shape& shape);
  // The file mapped read-only, or nullopt when it is missing or does not have `shape`.
  static std::optional<TermBlocks> map(const std::filesystem::path& file, const Shape& shape);
  // Stores these blocks; failures (a read-only cache, a full disk) are logged and otherwise ignored.
  void write(const std::filesystem::path& file) const;

  const float* floats() const { return reinterpret_cast<const float*>(base_ + floats_offset(shape_)); }
  const char* has_vector() const { return base_ + kHeaderBytes; }
  // For the caller filling blocks made in memory (null for a mapped file, which is read-only).
  float* floats_to_fill() { return heap_ ? reinterpret_cast<float*>(heap_.get() + floats_offset(shape_)) : nullptr; }
  char* has_vector_to_fill() { return heap_ ? heap_.get() + kHeaderBytes : nullptr; }

  static std::string key(const std::string& vectors_identity, const Shape& shape,
                         const std::vector<std::vector<std::string>>& term_lemmas);
  static std::filesystem::path file(const std::filesystem::path& dir, const std::string& scan, const std::string& key);

 private:
  static constexpr size_t kHeaderBytes = 32;
  TermBlocks(const Shape& shape, MappedFile file);
  static size_t floats_offset(const Shape& s) { return (kHeaderBytes + s.terms + 63) / 64 * 64; }
  static size_t bytes(const Shape& s) { return floats_offset(s) + s.floats * sizeof(float); }

  Shape shape_;
  std::shared_ptr<char> heap_;  // built here, or
  MappedFile file_;             // mapped
  const char* base_ = nullptr;  // whichever holds them
};

}  // namespace travel
