#pragma once
// A fresh directory under the system temp dir (for a test's files, logs and ipc sockets),
// removed with everything in it at scope exit; and where the shared R2R data lives, if anywhere.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef TRAVEL_SOURCE_DIR
#error "TRAVEL_SOURCE_DIR must name the source tree"
#endif

namespace travel::testing {

class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "travel-test-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  // The path of `name` inside the directory, as a string (log files, sockets).
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }
  // Writes `content` to `relative` (creating parent directories) and returns its path.
  std::filesystem::path write(const std::string& relative, const std::string& content) const {
    const auto file = path_ / relative;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << content;
    return file;
  }

 private:
  std::filesystem::path path_;
};

// The files directly in `dir` (none when it does not exist), e.g. what a cache stored.
inline std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  if (std::filesystem::exists(dir))
    for (const auto& entry : std::filesystem::directory_iterator(dir)) out.push_back(entry.path());
  return out;
}

// The shared R2R / Matterport3D data root ($TRAVEL_DATA_ROOT, else ../shared/data beside the
// source tree), or empty if this machine has none.
inline std::filesystem::path shared_data_root() {
  if (const char* env = std::getenv("TRAVEL_DATA_ROOT"); env && *env) return env;
  const std::filesystem::path beside = std::filesystem::path(TRAVEL_SOURCE_DIR) / ".." / "shared" / "data";
  return std::filesystem::exists(beside / "r2r") ? beside : std::filesystem::path();
}

}  // namespace travel::testing
