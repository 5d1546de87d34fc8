// travel-image-codec.so: OpenCV imgcodecs behind image_codec_abi.hpp, loaded by image_files.cpp.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-enum-enum-conversion"
#include <opencv2/imgcodecs.hpp>
#pragma GCC diagnostic pop

#include "common/images/image_codec_abi.hpp"

namespace {

using travel::images::ImageCodecTable;

bool read(const std::string& file, cv::Mat* out, std::string* error) {
  try {
    *out = cv::imread(file, cv::IMREAD_COLOR);
    if (out->empty()) *error = "could not be decoded";
    return !out->empty();
  } catch (const cv::Exception& e) {
    *error = e.what();
    return false;
  }
}

bool encode_jpeg(const cv::Mat& image, int quality, std::vector<unsigned char>* out, std::string* error) {
  try {
    if (cv::imencode(".jpg", image, *out, {cv::IMWRITE_JPEG_QUALITY, quality})) return true;
    *error = "the encoder refused the image";
  } catch (const cv::Exception& e) {
    *error = e.what();
  }
  return false;
}

bool write(const std::string& file, const cv::Mat& image, std::string* error) {
  try {
    if (cv::imwrite(file, image)) return true;
    *error = "is the directory writable?";
  } catch (const cv::Exception& e) {
    *error = e.what();
  }
  return false;
}

const ImageCodecTable kTable{travel::images::kImageCodecAbiVersion, &read, &encode_jpeg, &write};

}  // namespace

extern "C" __attribute__((visibility("default"))) const ImageCodecTable* travel_image_codec_v1() { return &kTable; }
