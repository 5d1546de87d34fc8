#include "common/images/image_files.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "common/core/error.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel::images {
namespace {

cv::Mat gradient() {
  cv::Mat image(24, 40, CV_8UC3);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) image.at<cv::Vec3b>(y, x) = {uchar(x * 6), uchar(y * 10), uchar(128)};
  return image;
}

TEST(ImageFiles, PngRoundTripIsExact) {
  testing::TempDir dir;
  const cv::Mat image = gradient();
  write_png(dir.path() / "g.png", image);
  const cv::Mat back = read_image(dir.path() / "g.png");
  ASSERT_EQ(back.size(), image.size());
  EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0);
}

TEST(ImageFiles, JpegDecodesToTheImageWithinItsLoss) {
  testing::TempDir dir;
  const cv::Mat image = gradient();
  const std::string jpeg = encode_jpeg(image, 95);
  ASSERT_GT(jpeg.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(jpeg[0]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(jpeg[1]), 0xD8);  // JPEG SOI
  std::ofstream(dir.path() / "g.jpg", std::ios::binary) << jpeg;
  const cv::Mat back = read_image(dir.path() / "g.jpg");
  ASSERT_EQ(back.size(), image.size());
  EXPECT_LT(cv::norm(back, image, cv::NORM_L1) / static_cast<double>(image.total() * 3), 4.0);
  EXPECT_LT(encode_jpeg(image, 10).size(), jpeg.size());
}

TEST(ImageFiles, BadFilesAreNamed) {
  testing::TempDir dir;
  EXPECT_NE(testing::error_of([&] { read_image(dir.path() / "absent.jpg"); }).find("absent.jpg does not exist"), std::string::npos);
  std::ofstream(dir.path() / "junk.jpg") << "not an image";
  EXPECT_NE(testing::error_of([&] { read_image(dir.path() / "junk.jpg"); }).find("junk.jpg could not be decoded"), std::string::npos);
  const auto unwritable = dir.path() / "no-such-dir" / "x.png";
  EXPECT_NE(testing::error_of([&] { write_png(unwritable, gradient()); }).find(unwritable.string()), std::string::npos);
}

TEST(ImageFiles, MissingModuleListsWhatWasTried) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "fake.so") << "not a shared object";
  const std::string text = testing::error_of([&] { check_image_codec({dir.path() / "absent.so", dir.path() / "fake.so"}); });
  EXPECT_NE(text.find("travel-image-codec.so"), std::string::npos) << text;
  EXPECT_NE(text.find((dir.path() / "absent.so").string()), std::string::npos) << text;
  EXPECT_NE(text.find((dir.path() / "fake.so").string()), std::string::npos) << text;
}

TEST(ImageFiles, TheModuleBesideTheExecutableLoads) {
  const auto candidates = image_codec_candidates();
  ASSERT_FALSE(candidates.empty());
  EXPECT_NO_THROW(check_image_codec(candidates));
}

}  // namespace
}  // namespace travel::images
