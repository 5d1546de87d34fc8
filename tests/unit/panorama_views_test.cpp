#include "common/images/panorama_views.hpp"

#include <gtest/gtest.h>

#include "common/core/error.hpp"

namespace travel::images {
namespace {

const cv::Vec3b kColours[8] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0},
                               {255, 0, 255}, {0, 255, 255}, {128, 0, 0}, {0, 128, 0}};

// Eight vertical strips, one per 45-degree heading sector, the top quarter of rows white and
// the bottom quarter black.
cv::Mat sector_strips() {
  cv::Mat image(180, 360, CV_8UC3);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x)
      image.at<cv::Vec3b>(y, x) = y < 45 ? cv::Vec3b(255, 255, 255) : y >= 135 ? cv::Vec3b(0, 0, 0) : kColours[x / 45];
  return image;
}

cv::Vec3b centre(const cv::Mat& view) { return view.at<cv::Vec3b>(view.rows / 2, view.cols / 2); }

const ViewGeometry kNarrow{10, 32, 24};

TEST(PanoramaViews, EquirectangularViewLooksAtItsHeadingAndElevation) {
  const auto source = PanoramaSource::equirectangular(sector_strips());
  for (int sector = 0; sector < 8; ++sector)
    EXPECT_EQ(centre(source.render({45.0 * sector + 22.5, 0}, kNarrow)), kColours[sector]) << "sector " << sector;
  EXPECT_EQ(centre(source.render({10, 70}, kNarrow)), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(centre(source.render({10, -70}, kNarrow)), cv::Vec3b(0, 0, 0));
}

TEST(PanoramaViews, HeadingOffsetTurnsThePanorama) {
  // The left edge is heading 90: what the image shows at sector 0 is seen at headings 90-135.
  const auto source = PanoramaSource::equirectangular(sector_strips(), 90);
  EXPECT_EQ(centre(source.render({112.5, 0}, kNarrow)), kColours[0]);
  EXPECT_EQ(centre(source.render({22.5, 0}, kNarrow)), kColours[6]);
}

TEST(PanoramaViews, ViewIsUprightAndNotMirrored) {
  const auto source = PanoramaSource::equirectangular(sector_strips());
  // Looking along the border of sectors 1 and 2 (heading 90): sector 1 on the left, 2 on the right.
  const cv::Mat view = source.render({90, 0}, {60, 64, 48});
  EXPECT_EQ(view.at<cv::Vec3b>(24, 4), kColours[1]);
  EXPECT_EQ(view.at<cv::Vec3b>(24, 60), kColours[2]);
  // Looking up at 30 degrees with a tall field of view: white at the top, not at the bottom.
  const cv::Mat up = source.render({22.5, 30}, {90, 48, 48});
  EXPECT_EQ(up.at<cv::Vec3b>(1, 24), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(up.at<cv::Vec3b>(46, 24), kColours[0]);
}

std::vector<cv::Mat> coloured_faces() {
  std::vector<cv::Mat> faces;
  for (int f = 0; f < 6; ++f) faces.emplace_back(32, 32, CV_8UC3, cv::Scalar(kColours[f]));
  return faces;
}

TEST(PanoramaViews, SkyboxViewLooksAtTheFaceItFaces) {
  const auto source = PanoramaSource::skybox(coloured_faces());
  EXPECT_EQ(centre(source.render({0, 0}, kNarrow)), kColours[1]);
  EXPECT_EQ(centre(source.render({90, 0}, kNarrow)), kColours[2]);
  EXPECT_EQ(centre(source.render({180, 0}, kNarrow)), kColours[3]);
  EXPECT_EQ(centre(source.render({270, 0}, kNarrow)), kColours[4]);
  EXPECT_EQ(centre(source.render({0, 89}, kNarrow)), kColours[0]);
  EXPECT_EQ(centre(source.render({0, -89}, kNarrow)), kColours[5]);
}

TEST(PanoramaViews, SkyboxUpFaceHasItsEdgeTowardsFaceOneAtTheBottom) {
  auto faces = coloured_faces();
  faces[0] = cv::Mat(32, 32, CV_8UC3, cv::Scalar(0, 0, 0));
  faces[0](cv::Rect(0, 16, 32, 16)).setTo(cv::Scalar(255, 255, 255));  // the half towards face 1
  const auto source = PanoramaSource::skybox(faces);
  EXPECT_EQ(centre(source.render({0, 60}, kNarrow)), cv::Vec3b(255, 255, 255));    // facing face 1, looking up
  EXPECT_EQ(centre(source.render({180, 60}, kNarrow)), cv::Vec3b(0, 0, 0));        // facing face 3
}

TEST(PanoramaViews, BadPanoramasAreErrors) {
  EXPECT_THROW(PanoramaSource::equirectangular(cv::Mat()), Error);
  auto faces = coloured_faces();
  faces.pop_back();
  EXPECT_THROW(PanoramaSource::skybox(faces), Error);
  faces = coloured_faces();
  faces[3] = cv::Mat(16, 32, CV_8UC3);
  EXPECT_THROW(PanoramaSource::skybox(faces), Error);
}

}  // namespace
}  // namespace travel::images
