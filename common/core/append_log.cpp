#include "common/core/append_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "common/core/error.hpp"

namespace travel {

namespace {

std::string errno_text() { return std::strerror(errno); }

// Makes a new directory entry durable too: fsync on the directory that holds it.
void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

uint64_t AppendLog::scan(const std::filesystem::path& file,
                         const std::function<void(std::string_view, uint64_t)>& line) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return 0;
  uint64_t offset = 0;
  std::string text;
  while (std::getline(in, text)) {
    if (in.eof()) break;  // no newline after it: torn
    line(text, offset);
    offset += text.size() + 1;
  }
  return offset;
}

AppendLog::AppendLog(std::filesystem::path file, bool fresh) : file_(std::move(file)) {
  std::error_code ec;
  if (file_.has_parent_path()) std::filesystem::create_directories(file_.parent_path(), ec);
  if (ec) throw Error("could not create the directory of " + file_.string() + ": " + ec.message());
  const bool existed = std::filesystem::exists(file_);
  const uint64_t complete = fresh ? 0 : scan(file_, [](std::string_view, uint64_t) {});
  fd_ = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (fresh ? O_TRUNC : 0), 0644);
  if (fd_ < 0) throw Error("could not open " + file_.string() + " for appending: " + errno_text());
  if (!fresh && ::ftruncate(fd_, static_cast<off_t>(complete)) != 0) {
    const std::string why = errno_text();
    ::close(fd_);
    throw Error("could not cut the torn last record off " + file_.string() + ": " + why);
  }
  if (!existed && file_.has_parent_path()) sync_directory(file_.parent_path());
}

AppendLog::~AppendLog() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendLog::append(std::string_view record) {
  write(record);
  sync();
}

void AppendLog::write(std::string_view record) {
  if (fd_ < 0) throw Error("appending to " + file_.string() + " after it was removed");
  std::string line;
  line.reserve(record.size() + 1);
  line.append(record);
  line.push_back('\n');
  // One write: a kill tears at most this line, never an earlier one.
  for (size_t written = 0; written < line.size();) {
    const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Error("could not append to " + file_.string() + ": " + errno_text());
    written += static_cast<size_t>(n);
  }
}

void AppendLog::sync() {
  if (fd_ < 0) return;  // removed: nothing left to make durable
  if (::fdatasync(fd_) != 0) throw Error("could not sync " + file_.string() + ": " + errno_text());
}

void AppendLog::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  std::filesystem::remove(file_, ec);
}

}  // namespace travel
