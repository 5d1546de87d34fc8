#pragma once
// One tiny equirectangular JPEG per viewpoint of every scan under a data root: panoramas for the
// VLM backends' tests, so that each node's prompt carries its own image.
#include <filesystem>
#include <string>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-enum-enum-conversion"  // OpenCV 4.6's headers
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#pragma GCC diagnostic pop

#include <nlohmann/json.hpp>

#include "tests/support/child_process.hpp"

namespace travel::testing {

inline void write_panoramas(const std::filesystem::path& data_root, const std::filesystem::path& image_root) {
  for (const auto& entry : std::filesystem::directory_iterator(data_root / "mp3d" / "connectivity")) {
    const std::string name = entry.path().filename().string();
    const std::string suffix = "_connectivity.json";
    if (!name.ends_with(suffix)) continue;
    const std::string scan = name.substr(0, name.size() - suffix.size());
    std::filesystem::create_directories(image_root / scan);
    int i = 0;
    for (const auto& node : nlohmann::json::parse(read_text_file(entry.path().string()))) {
      const int shade = i++;  // a colour of its own, so that no two nodes' prompts are the same
      cv::imwrite((image_root / scan / (node["image_id"].get<std::string>() + ".jpg")).string(),
                  cv::Mat(16, 32, CV_8UC3, cv::Scalar((37 * shade) % 256, (11 * shade) % 256, 90)));
    }
  }
}

}  // namespace travel::testing
