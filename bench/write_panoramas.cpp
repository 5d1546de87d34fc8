// travel-bench-write-panoramas DATA_ROOT IMAGE_ROOT [SCAN...]: one small equirectangular JPEG
// per viewpoint (<image_root>/<scan>/<viewpoint>.jpg, the VLM grounder's layout), coloured
// from a hash of the viewpoint id, for benchmarks that run the VLM grounder against the
// stand-in model server (bench/grounding_scaling.sh). No SCAN: every scan of the data root.
#include <filesystem>
#include <fstream>
#include <iostream>
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-enum-enum-conversion"  // OpenCV 4.6's headers
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#pragma GCC diagnostic pop

#include <nlohmann/json.hpp>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: travel-bench-write-panoramas DATA_ROOT IMAGE_ROOT [SCAN...]\n";
    return 2;
  }
  const std::filesystem::path data = argv[1], images = argv[2];
  std::vector<std::string> scans(argv + 3, argv + argc);
  const std::string suffix = "_connectivity.json";
  if (scans.empty())
    for (const auto& entry : std::filesystem::directory_iterator(data / "mp3d" / "connectivity")) {
      const std::string name = entry.path().filename().string();
      if (name.ends_with(suffix)) scans.push_back(name.substr(0, name.size() - suffix.size()));
    }
  size_t written = 0;
  for (const auto& scan : scans) {
    const auto file = data / "mp3d" / "connectivity" / (scan + suffix);
    std::ifstream in(file);
    if (!in) {
      std::cerr << "travel-bench-write-panoramas: cannot read " << file << "\n";
      return 1;
    }
    std::filesystem::create_directories(images / scan);
    for (const auto& node : nlohmann::json::parse(in)) {
      const std::string id = node.at("image_id").get<std::string>();
      const size_t h = std::hash<std::string>{}(id);
      const cv::Mat pano(16, 32, CV_8UC3, cv::Scalar(h & 255, (h >> 8) & 255, (h >> 16) & 255));
      if (!cv::imwrite((images / scan / (id + ".jpg")).string(), pano)) {
        std::cerr << "travel-bench-write-panoramas: cannot write under " << images / scan << "\n";
        return 1;
      }
      ++written;
    }
  }
  std::cout << written << " panoramas under " << images.string() << "\n";
  return 0;
}
