#include "common/model_client/panorama_images.hpp"

#include "common/core/error.hpp"
#include "common/images/image_files.hpp"

namespace travel::model {

ImageLayout parse_image_layout(const std::string& text) {
  if (text == "equirectangular") return ImageLayout::kEquirectangular;
  if (text == "skybox") return ImageLayout::kSkybox;
  throw Error("image layout '" + text + "' is not known (equirectangular | skybox)");
}

PanoramaImages::PanoramaImages(PanoramaImageOptions options) : options_(std::move(options)) {
  if (options_.max_side < 16) throw Error("panorama images: max_side must be at least 16 pixels");
  if (options_.jpeg_quality < 1 || options_.jpeg_quality > 100) throw Error("panorama images: jpeg_quality must be 1-100");
  for (int face : options_.skybox_faces)
    if (face < 0 || face > 5) throw Error("panorama images: skybox face " + std::to_string(face) + " is not 0-5");
}

std::vector<std::filesystem::path> PanoramaImages::files(const std::string& scan, const ViewpointId& viewpoint) const {
  const auto dir = options_.image_root / scan;
  if (options_.layout == ImageLayout::kEquirectangular) return {dir / (viewpoint + ".jpg")};
  std::vector<std::filesystem::path> out;
  for (int face : options_.skybox_faces)
    out.push_back(dir / "matterport_skybox_images" / (viewpoint + "_skybox" + std::to_string(face) + "_sami.jpg"));
  return out;
}

std::vector<cv::Mat> PanoramaImages::images(const std::string& scan, const ViewpointId& viewpoint) const {
  std::vector<cv::Mat> out;
  for (const auto& file : files(scan, viewpoint)) {
    if (!std::filesystem::is_regular_file(file))
      throw Error("panorama image " + file.string() + " of viewpoint " + viewpoint + " does not exist (check image_root and image_layout)");
    try {
      out.push_back(images::read_image(file));
    } catch (const Error& e) {
      throw Error(std::string("panorama ") + e.what());
    }
  }
  return out;
}

std::vector<std::string> PanoramaImages::jpegs(const std::string& scan, const ViewpointId& viewpoint) const {
  std::vector<std::string> out;
  const auto files = this->files(scan, viewpoint);
  std::vector<cv::Mat> decoded = images(scan, viewpoint);
  for (size_t i = 0; i < decoded.size(); ++i) {
    const auto& file = files[i];
    cv::Mat image = std::move(decoded[i]);
    const int longer = std::max(image.cols, image.rows);
    if (longer > options_.max_side) {
      const double scale = static_cast<double>(options_.max_side) / longer;
      cv::Mat resized;
      cv::resize(image, resized, cv::Size(), scale, scale, cv::INTER_AREA);
      image = resized;
    }
    try {
      out.push_back(images::encode_jpeg(image, options_.jpeg_quality));
    } catch (const Error& e) {
      throw Error("panorama image " + file.string() + ": " + e.what());
    }
  }
  return out;
}

}  // namespace travel::model
