#include "common/text/glove.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <functional>
#include <utility>

#include "common/core/cache_file.hpp"
#include "common/core/error.hpp"
#include "common/core/mapped_file.hpp"

namespace travel::text {

namespace {

constexpr size_t kHeaderBytes = 32;

struct Header {
  char magic[8];
  uint64_t count;
  uint32_t dim;
  uint32_t reserved;
  uint64_t vocabulary_bytes;
};
static_assert(sizeof(Header) == kHeaderBytes);

std::string how_to_create() {
  return "create it with ./setup.sh or tools/glove_convert/fetch_glove.sh <travel-glove-convert> " +
         default_word_vectors_path().string();
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw Error("word vectors " + path.string() + ": " + what + "; " + how_to_create());
}

size_t word_hash(std::string_view word) { return std::hash<std::string_view>{}(word); }

void normalise(const float* in, float* out, int dim) {
  double sq = 0.0;
  for (int i = 0; i < dim; ++i) sq += static_cast<double>(in[i]) * in[i];
  const double norm = std::sqrt(sq);
  for (int i = 0; i < dim; ++i) out[i] = norm > 0.0 ? static_cast<float>(in[i] / norm) : 0.0f;
}

}  // namespace

std::filesystem::path default_word_vectors_path() { return default_cache_dir() / kWordVectorsFile; }

WordVectors WordVectors::open(const std::filesystem::path& path) {
  std::string why;
  std::optional<MappedFile> mapped = MappedFile::open(path, why);
  if (!mapped) fail(path, why);
  const size_t bytes = mapped->size();
  if (bytes < kHeaderBytes) fail(path, "too short for a TRVLGLV1 header (" + std::to_string(bytes) + " bytes)");

  WordVectors vectors;
  vectors.file_ = std::move(*mapped);
  const char* base = vectors.file_.data();

  Header header;
  std::memcpy(&header, base, sizeof header);
  if (std::memcmp(header.magic, kWordVectorsMagic, sizeof header.magic) != 0)
    fail(path, "not a TRVLGLV1 file (bad magic)");
  if (header.dim == 0 || header.dim > 4096) fail(path, "implausible dimension " + std::to_string(header.dim));
  const uint64_t row_bytes = header.count * header.dim * sizeof(float);
  const uint64_t offsets_bytes = (header.count + 1) * sizeof(uint32_t);
  const uint64_t expected = kHeaderBytes + row_bytes + offsets_bytes + header.vocabulary_bytes;
  if (header.count > (uint64_t{1} << 32) || expected != bytes)
    fail(path, "size " + std::to_string(bytes) + " bytes does not match its header (expected " +
                   std::to_string(expected) + "): truncated or corrupt");

  vectors.count_ = header.count;
  vectors.dim_ = static_cast<int>(header.dim);
  vectors.rows_ = reinterpret_cast<const float*>(base + kHeaderBytes);
  vectors.offsets_ = reinterpret_cast<const uint32_t*>(base + kHeaderBytes + row_bytes);
  vectors.words_ = base + kHeaderBytes + row_bytes + offsets_bytes;

  const uint32_t* offsets = vectors.offsets_;
  if (offsets[0] != 0 || offsets[header.count] != header.vocabulary_bytes)
    fail(path, "vocabulary offsets do not span the vocabulary block");
  size_t slots = 16;
  while (slots < 2 * header.count) slots *= 2;
  vectors.slots_.assign(slots, 0);
  vectors.slot_mask_ = slots - 1;
  for (uint32_t r = 0; r < header.count; ++r) {
    if (offsets[r + 1] < offsets[r]) fail(path, "vocabulary offsets decrease at row " + std::to_string(r));
    const std::string_view w = vectors.word(r);
    for (size_t i = word_hash(w) & vectors.slot_mask_;; i = (i + 1) & vectors.slot_mask_) {
      uint32_t& slot = vectors.slots_[i];
      if (slot == 0) {
        slot = r + 1;
        break;
      }
      if (vectors.word(slot - 1) == w) break;  // a repeated word keeps its first row
    }
  }
  return vectors;
}

const float* WordVectors::find(std::string_view w) const {
  if (slots_.empty()) return nullptr;
  for (size_t i = word_hash(w) & slot_mask_;; i = (i + 1) & slot_mask_) {
    const uint32_t slot = slots_[i];
    if (slot == 0) return nullptr;
    if (word(slot - 1) == w) return row(slot - 1);
  }
}

std::string_view WordVectors::word(size_t r) const {
  return std::string_view(words_ + offsets_[r], offsets_[r + 1] - offsets_[r]);
}

WordVectorsWriter::WordVectorsWriter(const std::filesystem::path& path, int dim)
    : path_(path), dim_(dim), scratch_(static_cast<size_t>(dim)) {
  if (dim <= 0) throw Error("word vectors " + path.string() + ": dimension must be positive");
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw Error("cannot write word vectors " + path.string() + " (" + std::strerror(errno) + ")");
  const Header placeholder{};
  std::fwrite(&placeholder, sizeof placeholder, 1, file_);
}

WordVectorsWriter::~WordVectorsWriter() {
  if (file_) std::fclose(file_);
}

void WordVectorsWriter::add(std::string_view word, const float* vector) {
  if (!file_) throw Error("word vectors " + path_.string() + ": add() after finish()");
  if (!seen_.emplace(std::string(word), static_cast<uint32_t>(words_.size())).second)
    throw Error("word vectors " + path_.string() + ": word '" + std::string(word) + "' appears twice");
  normalise(vector, scratch_.data(), dim_);
  std::fwrite(scratch_.data(), sizeof(float), scratch_.size(), file_);
  words_.emplace_back(word);
}

void WordVectorsWriter::finish() {
  if (!file_) return;
  std::vector<uint32_t> offsets{0};
  uint64_t total = 0;
  for (const auto& w : words_) {
    total += w.size();
    if (total > UINT32_MAX) throw Error("word vectors " + path_.string() + ": vocabulary over 4 GiB");
    offsets.push_back(static_cast<uint32_t>(total));
  }
  std::fwrite(offsets.data(), sizeof(uint32_t), offsets.size(), file_);
  for (const auto& w : words_) std::fwrite(w.data(), 1, w.size(), file_);

  Header header{};
  std::memcpy(header.magic, kWordVectorsMagic, sizeof header.magic);
  header.count = words_.size();
  header.dim = static_cast<uint32_t>(dim_);
  header.vocabulary_bytes = total;
  std::fseek(file_, 0, SEEK_SET);
  std::fwrite(&header, sizeof header, 1, file_);
  const bool ok = std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) throw Error("failed writing word vectors " + path_.string() + " (disk full?)");
}

}  // namespace travel::text
