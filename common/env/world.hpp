#pragma once
// Loads each scan's Scene once, on first use, and shares it between threads.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/env/data_root.hpp"
#include "common/env/scene.hpp"
#include "common/env/visible_objects.hpp"

namespace travel {

enum class MapKind {
  kConnectivity,       // plan on the full Matterport3D navigation graph
  kTrainTrajectories,  // the paper's map: viewpoints and steps of the scan's R2R train paths
};

MapKind parse_map_kind(const std::string& text);  // "connectivity" | "train_trajectories"
std::string to_string(MapKind kind);

struct WorldOptions {
  // Without observations, scenes hold graphs only: for processes that never match phrases
  // (paths, the evaluator), which then skip reading the captions and objects.
  bool with_observations = true;
  std::filesystem::path cache_dir;  // parsed graphs are kept in cache_dir/graphs; empty: not kept
};

class World {
 public:
  World(DataRoot root, MapKind map_kind, WorldOptions options = {})
      : root_(std::move(root)), map_kind_(map_kind), options_(std::move(options)) {}

  const DataRoot& data_root() const { return root_; }
  MapKind map_kind() const { return map_kind_; }

  // Throws travel::Error naming the missing or malformed file.
  std::shared_ptr<const Scene> scene(const std::string& scan) const;
  // The scan's objects as REVERIE's scoring reads them (its objects file alone, with or without
  // with_observations), loaded once; throws travel::Error naming a missing or malformed file.
  std::shared_ptr<const VisibleObjects> visible_objects(const std::string& scan) const;

 private:
  // Each scan loads once; other scans load meanwhile on other threads.
  struct Slot {
    std::once_flag once;
    std::shared_ptr<const Scene> scene;
    std::exception_ptr error;
  };

  std::shared_ptr<const Scene> load(const std::string& scan) const;
  std::unique_ptr<NavGraph> train_map(const NavGraph& full) const;

  DataRoot root_;
  MapKind map_kind_;
  WorldOptions options_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::shared_ptr<Slot>> slots_;
  mutable std::mutex visible_mutex_;
  mutable std::map<std::string, std::shared_ptr<const VisibleObjects>> visible_;
  mutable std::once_flag train_paths_once_;
  mutable std::map<std::string, std::vector<Path>> train_paths_;
};

}  // namespace travel
