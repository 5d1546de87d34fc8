#include "common/core/file_bytes.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/core/error.hpp"

namespace travel {

namespace {

class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string read_file_bytes(const std::filesystem::path& path) {
  std::string bytes;
  read_file_bytes(path, bytes);
  return bytes;
}

// One read of the size fstat gives (a file that grows meanwhile is read to its end).
void read_file_bytes(const std::filesystem::path& path, std::string& bytes) {
  const Descriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0)
    throw Error("could not open " + path.string() + ": " + std::strerror(errno) + " (is the path valid?)");
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0) throw Error("could not read " + path.string() + ": " + std::strerror(errno));
  if (!S_ISREG(info.st_mode)) throw Error("could not read " + path.string() + ": not a regular file");
  bytes.resize(static_cast<size_t>(info.st_size));
  size_t filled = 0;
  char more[4096];  // past the size fstat gave, for a file that grows while it is read
  for (;;) {
    const bool in_place = filled < bytes.size();
    const ssize_t got = in_place ? ::read(fd.get(), bytes.data() + filled, bytes.size() - filled)
                                 : ::read(fd.get(), more, sizeof more);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw Error("could not read " + path.string() + ": " + std::strerror(errno));
    if (got == 0) break;
    if (!in_place) bytes.append(more, static_cast<size_t>(got));
    filled += static_cast<size_t>(got);
  }
  bytes.resize(filled);
}

}  // namespace travel
