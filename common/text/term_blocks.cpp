#include "common/text/term_blocks.hpp"

#include <cstring>
#include <new>

#include "common/core/cache_file.hpp"
#include "common/core/stable_hash.hpp"

namespace travel {

namespace {

constexpr char kMagic[8] = {'T', 'R', 'V', 'L', 'B', 'L', 'K', '1'};

struct Header {
  char magic[8];
  uint64_t terms, floats;
  uint32_t lanes, dim;
};
static_assert(sizeof(Header) == 32);

Header header_of(const TermBlocks::Shape& shape) {
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.terms = shape.terms, h.floats = shape.floats, h.lanes = shape.lanes, h.dim = shape.dim;
  return h;
}

}  // namespace

TermBlocks::TermBlocks(const Shape& shape, MappedFile file)
    : shape_(shape), file_(std::move(file)), base_(file_.data()) {}

TermBlocks::TermBlocks(const Shape& shape) : shape_(shape) {
  constexpr std::align_val_t kLine{64};  // the floats on a cache line here too, as when mapped
  heap_ = std::shared_ptr<char>(static_cast<char*>(::operator new[](bytes(shape), kLine)),
                                [](char* p) { ::operator delete[](p, kLine); });
  base_ = heap_.get();
  const Header h = header_of(shape);
  std::memcpy(heap_.get(), &h, sizeof h);
  std::memset(heap_.get() + kHeaderBytes + shape.terms, 0, floats_offset(shape) - kHeaderBytes - shape.terms);
}

std::optional<TermBlocks> TermBlocks::map(const std::filesystem::path& file, const Shape& shape) {
  std::string why;  // a missing or unreadable file is simply built again
  std::optional<MappedFile> mapped = MappedFile::open(file, why);
  const Header h = header_of(shape);
  if (!mapped || mapped->size() != bytes(shape) || std::memcmp(mapped->data(), &h, sizeof h) != 0) return std::nullopt;
  return TermBlocks(shape, std::move(*mapped));
}

void TermBlocks::write(const std::filesystem::path& file) const {
  store_cache_file(file, std::string_view(base_, bytes(shape_)), "term blocks");
}

std::string TermBlocks::key(const std::string& vectors_identity, const Shape& shape,
                            const std::vector<std::vector<std::string>>& term_lemmas) {
  const std::string numbers = std::to_string(shape.terms) + " " + std::to_string(shape.floats) + " " +
                              std::to_string(shape.lanes) + " " + std::to_string(shape.dim);
  FastContentHasher hasher;
  for (const std::string_view part : {std::string_view("term blocks 2"), std::string_view(vectors_identity),
                                      std::string_view(numbers)})
    hasher.add(part);
  for (const auto& lemmas : term_lemmas) {
    hasher.add("|");
    for (const auto& lemma : lemmas) hasher.add(lemma);
  }
  return hasher.hex();
}

std::filesystem::path TermBlocks::file(const std::filesystem::path& dir, const std::string& scan, const std::string& key) {
  return dir / (scan + "-" + key + ".blocks");
}

}  // namespace travel
