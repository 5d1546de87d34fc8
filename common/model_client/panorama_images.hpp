#pragma once
// The panorama images of a viewpoint, as JPEG bytes ready for a vision-language model, read
// from the image root in one of two layouts:
//   equirectangular: <image_root>/<scan>/<viewpoint>.jpg
//   skybox:          <image_root>/<scan>/matterport_skybox_images/<viewpoint>_skybox<face>_sami.jpg
//                    (the Matterport3D download layout; face 0 up, 1-4 around, 5 down)
// Each image is shrunk so its longer side is at most max_side pixels and re-encoded as JPEG.
#include <filesystem>
#include <string>
#include <vector>

#include "common/domain/types.hpp"
#include "common/images/opencv_headers.hpp"

namespace travel::model {

enum class ImageLayout { kEquirectangular, kSkybox };

ImageLayout parse_image_layout(const std::string& text);  // "equirectangular" | "skybox"

struct PanoramaImageOptions {
  std::filesystem::path image_root;
  ImageLayout layout = ImageLayout::kEquirectangular;
  std::vector<int> skybox_faces{0, 1, 2, 3, 4, 5};
  int max_side = 1024;
  int jpeg_quality = 85;
};

class PanoramaImages {
 public:
  explicit PanoramaImages(PanoramaImageOptions options);

  // The files read for a viewpoint, in the order the model sees them.
  std::vector<std::filesystem::path> files(const std::string& scan, const ViewpointId& viewpoint) const;
  // The decoded images as read, in files() order; throws travel::Error naming the file that is
  // missing or cannot be decoded.
  std::vector<cv::Mat> images(const std::string& scan, const ViewpointId& viewpoint) const;
  // Each image shrunk to max_side and encoded; throws as images() does.
  std::vector<std::string> jpegs(const std::string& scan, const ViewpointId& viewpoint) const;

  const PanoramaImageOptions& options() const { return options_; }

 private:
  PanoramaImageOptions options_;
};

}  // namespace travel::model
