#pragma once
// Reading, encoding and writing image files. OpenCV's imgcodecs does the work, but it is loaded
// only on first use, from the travel-image-codec.so module next to the executable: the Debian
// build of imgcodecs pulls in ~140 shared libraries (GDAL, GDCM, HDF5, ...), which cost every
// process ~0.12 s to start although most never touch an image.
#include <filesystem>
#include <string>
#include <vector>

#include "common/images/opencv_headers.hpp"

namespace travel::images {

// A colour (BGR) image; throws travel::Error naming the file when it is missing or undecodable.
cv::Mat read_image(const std::filesystem::path& file);
// JPEG bytes at `quality` (1-100); throws travel::Error if encoding fails.
std::string encode_jpeg(const cv::Mat& image, int quality);
// Writes a PNG; throws travel::Error naming the file when it cannot be written.
void write_png(const std::filesystem::path& file, const cv::Mat& image);

// Where the module is looked for, in order: $TRAVEL_IMAGE_CODEC if set, then beside the
// running executable, then ../lib/travel-cpp/ from it.
std::vector<std::filesystem::path> image_codec_candidates();
// Loads the first candidate that opens; throws travel::Error listing every candidate tried and
// why each failed. (The first successful load is kept for the process; this is for tests.)
void check_image_codec(const std::vector<std::filesystem::path>& candidates);

}  // namespace travel::images
