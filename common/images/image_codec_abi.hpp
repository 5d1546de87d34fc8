#pragma once
// The C entry point between travel_common and travel-image-codec.so (image_codec_module.cpp).
// Both are built together from this tree, so C++ types cross it; errors come back as text, not
// exceptions. Bump the version when the table changes.
#include <string>
#include <vector>

#include "common/images/opencv_headers.hpp"

namespace travel::images {

inline constexpr int kImageCodecAbiVersion = 1;
inline constexpr const char* kImageCodecEntryPoint = "travel_image_codec_v1";

struct ImageCodecTable {
  int version;
  // Each returns false and fills *error on failure.
  bool (*read)(const std::string& file, cv::Mat* out, std::string* error);
  bool (*encode_jpeg)(const cv::Mat& image, int quality, std::vector<unsigned char>* out, std::string* error);
  bool (*write)(const std::string& file, const cv::Mat& image, std::string* error);
};

}  // namespace travel::images

extern "C" {
using TravelImageCodecEntry = const travel::images::ImageCodecTable* (*)();
}
