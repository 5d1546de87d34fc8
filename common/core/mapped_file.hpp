#pragma once
// A whole file mapped read-only: every process that maps the same file shares its pages. Copies
// share the mapping, which goes with the last of them. The file must be replaced by rename,
// never rewritten or truncated in place, while anything maps it.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace travel {

class MappedFile {
 public:
  // The mapping, or nullopt with `why` ("cannot open (No such file or directory)", "cannot stat",
  // "cannot mmap (...)"); an empty file maps to no bytes.
  static std::optional<MappedFile> open(const std::filesystem::path& file, std::string& why);

  const char* data() const { return data_.get(); }
  size_t size() const { return size_; }
  // Which file was mapped, for keys of what is derived from it: its absolute path, size,
  // modification time and device:inode when opened.
  const std::string& identity() const { return identity_; }

 private:
  std::shared_ptr<const char> data_;
  size_t size_ = 0;
  std::string identity_;
};

}  // namespace travel
