#include "common/images/image_files.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <mutex>

#include "common/core/error.hpp"
#include "common/images/image_codec_abi.hpp"

namespace travel::images {

namespace {

constexpr const char* kModuleName = "travel-image-codec.so";

const ImageCodecTable* open_module(const std::filesystem::path& file, std::string& why) {
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    why = ::dlerror();
    return nullptr;
  }
  const auto entry = reinterpret_cast<TravelImageCodecEntry>(::dlsym(handle, kImageCodecEntryPoint));
  const ImageCodecTable* table = entry ? entry() : nullptr;
  if (!table || table->version != kImageCodecAbiVersion) {
    why = entry ? "its table is version " + std::to_string(table ? table->version : 0) + ", this build needs " +
                      std::to_string(kImageCodecAbiVersion)
                : std::string("it has no ") + kImageCodecEntryPoint;
    ::dlclose(handle);
    return nullptr;
  }
  return table;  // never closed: the table is used until the process exits
}

const ImageCodecTable& load(const std::vector<std::filesystem::path>& candidates) {
  std::string tried;
  for (const auto& file : candidates) {
    std::string why;
    if (const ImageCodecTable* table = open_module(file, why)) return *table;
    tried += "\n  " + file.string() + ": " + why;
  }
  throw Error(std::string("image files need ") + kModuleName + " (OpenCV imgcodecs), installed beside the travel "
              "executables or named by TRAVEL_IMAGE_CODEC; tried:" + tried);
}

const ImageCodecTable& codec() {
  static std::once_flag once;
  static const ImageCodecTable* table = nullptr;
  std::call_once(once, [] { table = &load(image_codec_candidates()); });  // a throw leaves it for a retry
  return *table;
}

}  // namespace

std::vector<std::filesystem::path> image_codec_candidates() {
  std::vector<std::filesystem::path> out;
  if (const char* named = std::getenv("TRAVEL_IMAGE_CODEC"); named && *named) out.emplace_back(named);
  std::error_code failed;
  const auto executable = std::filesystem::read_symlink("/proc/self/exe", failed);
  if (!failed) {
    out.push_back(executable.parent_path() / kModuleName);
    out.push_back(executable.parent_path().parent_path() / "lib" / "travel-cpp" / kModuleName);
  }
  return out;
}

void check_image_codec(const std::vector<std::filesystem::path>& candidates) { load(candidates); }

cv::Mat read_image(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file)) throw Error("image " + file.string() + " does not exist");
  cv::Mat image;
  std::string error;
  if (!codec().read(file.string(), &image, &error)) throw Error("image " + file.string() + " " + error);
  return image;
}

std::string encode_jpeg(const cv::Mat& image, int quality) {
  std::vector<unsigned char> bytes;
  std::string error;
  if (!codec().encode_jpeg(image, quality, &bytes, &error))
    throw Error("could not encode a " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                " image as JPEG: " + error);
  return {bytes.begin(), bytes.end()};
}

void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  std::string error;
  if (!codec().write(file.string(), image, &error)) throw Error("could not write " + file.string() + ": " + error);
}

}  // namespace travel::images
