#include "common/core/mapped_file.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace travel {

std::optional<MappedFile> MappedFile::open(const std::filesystem::path& file, std::string& why) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    why = std::string("cannot open (") + std::strerror(errno) + ")";
    return std::nullopt;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    why = "cannot stat";
    return std::nullopt;
  }
  MappedFile mapped;
  mapped.size_ = static_cast<size_t>(st.st_size);
  mapped.identity_ = std::filesystem::absolute(file).string() + " " + std::to_string(st.st_size) + " " +
                     std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec) + " " +
                     std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  if (mapped.size_ > 0) {
    void* bytes = ::mmap(nullptr, mapped.size_, PROT_READ, MAP_SHARED, fd, 0);
    if (bytes == MAP_FAILED) {
      why = std::string("cannot mmap (") + std::strerror(errno) + ")";
      ::close(fd);
      return std::nullopt;
    }
    const size_t size = mapped.size_;
    mapped.data_ = std::shared_ptr<const char>(static_cast<const char*>(bytes),
                                               [size](const char* p) { ::munmap(const_cast<char*>(p), size); });
  }
  ::close(fd);
  return mapped;
}

}  // namespace travel
