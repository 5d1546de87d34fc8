#include "common/core/cache_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <fstream>

#include <spdlog/spdlog.h>

#include "common/core/error.hpp"
#include "common/core/file_bytes.hpp"

namespace travel {

std::filesystem::path default_cache_dir() {
  if (const char* dir = std::getenv("TRAVEL_CACHE_DIR"); dir && *dir) return dir;
  const char* home = std::getenv("HOME");
  return std::filesystem::path(home && *home ? home : ".") / ".cache" / "travel-cpp";
}

std::filesystem::path cache_subdir(const std::filesystem::path& cache_dir, std::string_view kind) {
  return cache_dir.empty() ? cache_dir : cache_dir / kind;
}

bool read_cache_file(const std::filesystem::path& file, std::string& bytes) {
  std::error_code absent;
  if (!std::filesystem::is_regular_file(file, absent)) return false;
  try {
    read_file_bytes(file, bytes);
    return true;
  } catch (const Error&) {
    return false;
  }
}

bool store_cache_file(const std::filesystem::path& file, std::string_view bytes, const std::string& what) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  // Unique per call: two threads of a process may store the same file at once (PhraseMatcher
  // lets threads racing on one scan both build it), and one must not write into the other's.
  static std::atomic<uint64_t> stores{0};
  const auto temporary = file.string() + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(stores++);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      spdlog::warn("could not write the {} cache {}: skipped", what, temporary);
      std::filesystem::remove(temporary, ec);
      return false;
    }
  }
  std::filesystem::rename(temporary, file, ec);
  if (ec) {
    spdlog::warn("could not store the {} cache {}: {}", what, file.string(), ec.message());
    std::filesystem::remove(temporary, ec);
    return false;
  }
  return true;
}

}  // namespace travel
