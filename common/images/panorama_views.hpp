#pragma once
// Perspective views rendered from a viewpoint's panorama, as a camera standing there would
// see them: the crops `travel caption` shows a vision-language model.
//
// Angles are in degrees of the simulator's absolute heading (clockwise, R2R's frame) and
// elevation (up positive). A panorama is either
//   - one equirectangular image: columns span 360 degrees of heading from `heading_offset` at
//     the left edge, rows +90 (top) to -90 (bottom) of elevation; or
//   - six skybox faces (Matterport3D order: 0 up, 1-4 around, 5 down), face 1 centred on
//     heading `heading_offset`, faces 2-4 each 90 degrees further clockwise; the up and down
//     faces have their edge towards face 1 at the bottom and the top respectively.
#include <vector>

#include "common/images/opencv_headers.hpp"

namespace travel::images {

struct ViewDirection {
  double heading_deg = 0;
  double elevation_deg = 0;
};

struct ViewGeometry {
  double horizontal_fov_deg = 60;
  int width = 384;
  int height = 288;
};

class PanoramaSource {
 public:
  // Throws travel::Error when the image is empty.
  static PanoramaSource equirectangular(cv::Mat image, double heading_offset_deg = 0);
  // Throws travel::Error unless there are six non-empty square faces of one size.
  static PanoramaSource skybox(std::vector<cv::Mat> faces, double heading_offset_deg = 0);

  // A BGR image of what a camera looking in `direction` sees, bilinearly sampled.
  cv::Mat render(const ViewDirection& direction, const ViewGeometry& geometry) const;

 private:
  PanoramaSource() = default;
  // The colour seen along the unit vector (east, north, up), already turned by heading_offset.
  cv::Vec3b sample(double east, double north, double up) const;

  std::vector<cv::Mat> images_;  // one equirectangular image, or the six faces
  double heading_offset_deg_ = 0;
};

}  // namespace travel::images
