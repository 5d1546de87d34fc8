#pragma once
// GloVe word vectors in a compact binary file that is memory-mapped read-only, so every worker
// process on a host shares the same pages and opening it costs one pass over the vocabulary
// (hashing each word into a flat open-addressing table of row numbers).
//
// File layout (little-endian, "TRVLGLV1" format):
//   offset 0   char[8]   magic "TRVLGLV1"
//   offset 8   uint64    count: number of words (rows)
//   offset 16  uint32    dim: floats per row
//   offset 20  uint32    reserved, 0
//   offset 24  uint64    vocabulary_bytes: size of the concatenated words
//   offset 32  float32   count x dim, row r = the L2-normalised vector of word r
//   then       uint32    count + 1 offsets into the word bytes (first 0, last vocabulary_bytes)
//   then       char      vocabulary_bytes of UTF-8 words, concatenated without separators
// The file size must be exactly the sum of these parts.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/core/mapped_file.hpp"

namespace travel::text {

inline constexpr char kWordVectorsMagic[8] = {'T', 'R', 'V', 'L', 'G', 'L', 'V', '1'};

// Where setup.sh / tools/glove_convert/fetch_glove.sh put the converted GloVe 6B 100-d vectors:
// kWordVectorsFile in a cache directory, by default ${TRAVEL_CACHE_DIR:-$HOME/.cache/travel-cpp}.
inline constexpr const char* kWordVectorsFile = "glove-6B-100d.bin";
std::filesystem::path default_word_vectors_path();

class WordVectors {
 public:
  // Maps `path` read-only. A missing, truncated or corrupt file throws travel::Error naming the
  // file and saying how to create it.
  static WordVectors open(const std::filesystem::path& path);

  WordVectors(WordVectors&& other) noexcept = default;
  WordVectors& operator=(WordVectors&& other) noexcept = default;
  WordVectors(const WordVectors&) = delete;
  WordVectors& operator=(const WordVectors&) = delete;

  // The unit-length row of `word` (exact, case-sensitive), nullptr if it is not in the vocabulary.
  const float* find(std::string_view word) const;
  int dim() const { return dim_; }
  size_t size() const { return count_; }
  std::string_view word(size_t row) const;
  // Which file this is, for keys of what is derived from it (PhraseMatcher's term blocks): its
  // path, size, modification time and inode, as opened.
  const std::string& identity() const { return file_.identity(); }
  const float* row(size_t r) const { return rows_ + r * static_cast<size_t>(dim_); }

 private:
  WordVectors() = default;

  MappedFile file_;  // rows_, offsets_ and words_ point into it
  size_t count_ = 0;
  int dim_ = 0;
  const float* rows_ = nullptr;
  const uint32_t* offsets_ = nullptr;
  const char* words_ = nullptr;
  std::vector<uint32_t> slots_;  // power-of-two table, linear probing: row + 1, 0 = empty
  size_t slot_mask_ = 0;
};

// Writes a TRVLGLV1 file one row at a time with bounded memory (the converter): rows go
// straight to disk, only the words are kept until finish().
class WordVectorsWriter {
 public:
  WordVectorsWriter(const std::filesystem::path& path, int dim);
  ~WordVectorsWriter();
  WordVectorsWriter(const WordVectorsWriter&) = delete;
  WordVectorsWriter& operator=(const WordVectorsWriter&) = delete;

  // `vector` has dim() floats; it is L2-normalised before it is written. A repeated word is an
  // error (the lookup could not reach its second row).
  void add(std::string_view word, const float* vector);
  // Appends the vocabulary and patches the header; the file is valid only after this.
  void finish();
  int dim() const { return dim_; }
  size_t size() const { return words_.size(); }

 private:
  std::filesystem::path path_;
  int dim_;
  std::FILE* file_ = nullptr;
  std::vector<std::string> words_;
  std::unordered_map<std::string, uint32_t> seen_;
  std::vector<float> scratch_;
};

}  // namespace travel::text
