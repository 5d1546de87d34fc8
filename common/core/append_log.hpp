#pragma once
// A file of text lines that only grows, each line on disk (fdatasync) before append() returns:
// the journal a process reads back after it was killed. A process killed in the middle of
// append() leaves at most its last line torn (without its newline); reading skips it and
// reopening for append cuts it off, so the next record starts on a line of its own.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace travel {

class AppendLog {
 public:
  // Calls `line` with each complete line of `file` (without its newline) and the offset where
  // it starts; the bytes past the last newline are a torn record and are not passed. Returns
  // the length of the complete part (0 when the file does not exist).
  static uint64_t scan(const std::filesystem::path& file,
                       const std::function<void(std::string_view line, uint64_t offset)>& line);

  // Opens `file` for appending, creating it and its directory; `fresh` empties it first,
  // otherwise a torn last line is cut off. Throws travel::Error naming the file.
  AppendLog(std::filesystem::path file, bool fresh);
  ~AppendLog();
  AppendLog(const AppendLog&) = delete;
  AppendLog& operator=(const AppendLog&) = delete;

  // Writes `record` and a newline and waits until they are on disk. `record` must not hold a
  // newline. Throws travel::Error naming the file.
  void append(std::string_view record);
  // The same without waiting for the disk, for a group of records made durable together by
  // sync(): what is not synced yet may be lost by a crash of the machine, not of the process.
  void write(std::string_view record);
  void sync();

  // Closes and deletes the file.
  void remove();

  [[nodiscard]] const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace travel
