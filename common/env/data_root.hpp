#pragma once
// The on-disk layout of a data root (../shared/data, or the bundled demo world), optionally with
// an observations overlay: a folder laid out as a data root's observations/ part (what
// `travel caption` writes), whose captions and objects files, where it has them, are read
// instead of the root's.
#include <filesystem>
#include <string>

#include "common/domain/episode.hpp"

namespace travel {

class DataRoot {
 public:
  explicit DataRoot(std::filesystem::path root, std::filesystem::path observations_overlay = {})
      : root_(std::move(root)), overlay_(std::move(observations_overlay)) {}

  const std::filesystem::path& root() const { return root_; }
  const std::filesystem::path& observations_overlay() const { return overlay_; }
  std::filesystem::path connectivity(const std::string& scan) const {
    return root_ / "mp3d" / "connectivity" / (scan + "_connectivity.json");
  }
  std::filesystem::path captions(const std::string& scan) const { return observation("captions", scan); }
  std::filesystem::path objects(const std::string& scan) const { return observation("objects", scan); }
  // R2R split file: "val_seen" -> r2r/R2R_val_seen.json.
  std::filesystem::path split(const std::string& name) const { return root_ / "r2r" / ("R2R_" + name + ".json"); }
  // The task's split file: R2R as above, REVERIE "val_seen" -> reverie/REVERIE_val_seen.json.
  std::filesystem::path split(const std::string& name, Task task) const {
    return task == Task::kReverie ? root_ / "reverie" / ("REVERIE_" + name + ".json") : split(name);
  }

 private:
  std::filesystem::path observation(const std::string& kind, const std::string& scan) const {
    const std::filesystem::path relative = std::filesystem::path("observations") / kind / (scan + ".json");
    if (!overlay_.empty() && std::filesystem::exists(overlay_ / relative)) return overlay_ / relative;
    return root_ / relative;
  }

  std::filesystem::path root_;
  std::filesystem::path overlay_;
};

}  // namespace travel
