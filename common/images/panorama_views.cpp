#include "common/images/panorama_views.hpp"

#include <algorithm>
#include <cmath>

#include "common/core/error.hpp"

namespace travel::images {

namespace {

constexpr double kPi = 3.14159265358979323846;
double radians(double degrees) { return degrees * kPi / 180.0; }

// Bilinear sample at continuous pixel coordinates (pixel centres at +0.5), wrapping columns
// when `wrap_columns` (the seam of an equirectangular image), clamping otherwise.
cv::Vec3b bilinear(const cv::Mat& image, double x, double y, bool wrap_columns) {
  x -= 0.5;
  y -= 0.5;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  const auto column = [&](int c) {
    if (wrap_columns) return ((c % image.cols) + image.cols) % image.cols;
    return std::clamp(c, 0, image.cols - 1);
  };
  const auto row = [&](int r) { return std::clamp(r, 0, image.rows - 1); };
  const cv::Vec3b& a = image.at<cv::Vec3b>(row(y0), column(x0));
  const cv::Vec3b& b = image.at<cv::Vec3b>(row(y0), column(x0 + 1));
  const cv::Vec3b& c = image.at<cv::Vec3b>(row(y0 + 1), column(x0));
  const cv::Vec3b& d = image.at<cv::Vec3b>(row(y0 + 1), column(x0 + 1));
  cv::Vec3b out;
  for (int k = 0; k < 3; ++k) {
    const double top = a[k] * (1 - fx) + b[k] * fx, bottom = c[k] * (1 - fx) + d[k] * fx;
    out[k] = static_cast<uchar>(std::clamp(std::lround(top * (1 - fy) + bottom * fy), 0L, 255L));
  }
  return out;
}

}  // namespace

PanoramaSource PanoramaSource::equirectangular(cv::Mat image, double heading_offset_deg) {
  if (image.empty()) throw Error("equirectangular panorama is empty");
  PanoramaSource source;
  source.images_.push_back(std::move(image));
  source.heading_offset_deg_ = heading_offset_deg;
  return source;
}

PanoramaSource PanoramaSource::skybox(std::vector<cv::Mat> faces, double heading_offset_deg) {
  if (faces.size() != 6) throw Error("a skybox has 6 faces, not " + std::to_string(faces.size()));
  for (size_t i = 0; i < faces.size(); ++i)
    if (faces[i].empty() || faces[i].cols != faces[i].rows || faces[i].size() != faces[0].size())
      throw Error("skybox face " + std::to_string(i) + " is not a square of the other faces' size");
  PanoramaSource source;
  source.images_ = std::move(faces);
  source.heading_offset_deg_ = heading_offset_deg;
  return source;
}

cv::Vec3b PanoramaSource::sample(double east, double north, double up) const {
  if (images_.size() == 1) {
    const cv::Mat& image = images_[0];
    double heading = std::atan2(east, north) / (2 * kPi);  // turns, -0.5..0.5
    heading -= std::floor(heading);
    const double elevation = std::atan2(up, std::hypot(east, north));
    return bilinear(image, heading * image.cols, (0.5 - elevation / kPi) * image.rows, true);
  }
  const double size = images_[0].cols;
  const auto at = [&](int face, double right, double down, double forward) {
    return bilinear(images_[face], (right / forward + 1) / 2 * size, (down / forward + 1) / 2 * size, false);
  };
  const double ae = std::abs(east), an = std::abs(north), au = std::abs(up);
  if (au >= ae && au >= an) return up > 0 ? at(0, east, north, au) : at(5, east, -north, au);
  if (an >= ae) return north > 0 ? at(1, east, -up, an) : at(3, -east, -up, an);
  return east > 0 ? at(2, -north, -up, ae) : at(4, north, -up, ae);
}

cv::Mat PanoramaSource::render(const ViewDirection& direction, const ViewGeometry& geometry) const {
  if (geometry.width < 1 || geometry.height < 1 || geometry.horizontal_fov_deg <= 0 || geometry.horizontal_fov_deg >= 180)
    throw Error("a view needs a positive size and a field of view between 0 and 180 degrees");
  cv::Mat view(geometry.height, geometry.width, CV_8UC3);
  const double focal = geometry.width / 2.0 / std::tan(radians(geometry.horizontal_fov_deg) / 2);
  const double heading = radians(direction.heading_deg - heading_offset_deg_);
  const double elevation = radians(direction.elevation_deg);
  const double ch = std::cos(heading), sh = std::sin(heading), ce = std::cos(elevation), se = std::sin(elevation);
  for (int v = 0; v < geometry.height; ++v) {
    for (int u = 0; u < geometry.width; ++u) {
      // Camera frame: right, up, forward; pitched up by the elevation, then turned clockwise.
      const double right = u + 0.5 - geometry.width / 2.0, up = geometry.height / 2.0 - (v + 0.5);
      const double forward = focal * ce - up * se, lifted = focal * se + up * ce;
      const double east = forward * sh + right * ch, north = forward * ch - right * sh;
      const double norm = std::sqrt(east * east + north * north + lifted * lifted);
      view.at<cv::Vec3b>(v, u) = sample(east / norm, north / norm, lifted / norm);
    }
  }
  return view;
}

}  // namespace travel::images
