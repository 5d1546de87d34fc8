#include "common/text/term_blocks.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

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

TermBlocks::TermBlocks(const Shape& shape, std::shared_ptr<char> memory)
    : shape_(shape), memory_(std::move(memory)), base_(memory_.get()) {}

TermBlocks::TermBlocks(const Shape& shape) : shape_(shape) {
  constexpr std::align_val_t kLine{64};  // the floats on a cache line here too, as when mapped
  memory_ = std::shared_ptr<char>(static_cast<char*>(::operator new[](bytes(shape), kLine)),
                                  [](char* p) { ::operator delete[](p, kLine); });
  base_ = memory_.get();
  const Header h = header_of(shape);
  std::memcpy(base_, &h, sizeof h);
  std::memset(base_ + kHeaderBytes + shape.terms, 0, floats_offset(shape) - kHeaderBytes - shape.terms);
}

std::optional<TermBlocks> TermBlocks::map(const std::filesystem::path& file, const Shape& shape) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  const size_t want = bytes(shape);
  if (::fstat(fd, &st) != 0 || static_cast<size_t>(st.st_size) != want) {
    ::close(fd);
    return std::nullopt;
  }
  void* mapping = ::mmap(nullptr, want, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (mapping == MAP_FAILED) return std::nullopt;
  std::shared_ptr<char> memory(static_cast<char*>(mapping), [want](char* p) { ::munmap(p, want); });
  const Header h = header_of(shape);
  if (std::memcmp(memory.get(), &h, sizeof h) != 0) return std::nullopt;
  return TermBlocks(shape, std::move(memory));
}

void TermBlocks::write(const std::filesystem::path& file) const {
  store_cache_file(file, std::string_view(base_, bytes(shape_)), "term blocks");
}

std::string TermBlocks::key(const std::string& vectors_identity, const Shape& shape,
                            const std::vector<std::vector<std::string>>& term_lemmas) {
  const std::string numbers = std::to_string(shape.terms) + " " + std::to_string(shape.floats) + " " +
                              std::to_string(shape.lanes) + " " + std::to_string(shape.dim);
  std::vector<std::string_view> parts{"term blocks 1", vectors_identity, numbers};
  for (const auto& lemmas : term_lemmas) {
    parts.push_back("|");
    parts.insert(parts.end(), lemmas.begin(), lemmas.end());
  }
  return content_hash(parts);
}

std::filesystem::path TermBlocks::file(const std::filesystem::path& dir, const std::string& scan, const std::string& key) {
  return dir / (scan + "-" + key + ".blocks");
}

}  // namespace travel
