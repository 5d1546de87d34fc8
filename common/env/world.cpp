#include "common/env/world.hpp"

#include <algorithm>
#include <cctype>

#include "common/core/cache_file.hpp"
#include "common/core/error.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/env/connectivity_cache.hpp"

namespace travel {

MapKind parse_map_kind(const std::string& text) {
  if (text == "connectivity") return MapKind::kConnectivity;
  if (text == "train_trajectories") return MapKind::kTrainTrajectories;
  throw Error("map '" + text + "' is not one of: connectivity, train_trajectories");
}

std::string to_string(MapKind kind) {
  return kind == MapKind::kConnectivity ? "connectivity" : "train_trajectories";
}

namespace {

// Scan names arrive in requests from the network and become file names: only Matterport3D's
// letters and digits (and the demo world's '_' and '-') may.
void require_scan_name(const std::string& scan) {
  const bool ok = !scan.empty() && scan.size() <= 64 && std::all_of(scan.begin(), scan.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-';
  });
  if (!ok) throw Error("scan name '" + scan.substr(0, 80) + "' is not a scan (1 to 64 letters, digits, '_' or '-')");
}

}  // namespace

std::shared_ptr<const Scene> World::scene(const std::string& scan) const {
  require_scan_name(scan);
  std::shared_ptr<Slot> slot;
  {
    std::lock_guard lock(mutex_);
    auto& entry = slots_[scan];
    if (!entry) entry = std::make_shared<Slot>();
    slot = entry;
  }
  std::call_once(slot->once, [&] {
    try {
      slot->scene = load(scan);
    } catch (...) {
      slot->error = std::current_exception();
    }
  });
  if (slot->error) {
    // Not kept: a name asked once must not cost memory for good, and a fixed file loads next time.
    std::lock_guard lock(mutex_);
    if (auto it = slots_.find(scan); it != slots_.end() && it->second == slot) slots_.erase(it);
    std::rethrow_exception(slot->error);
  }
  return slot->scene;
}

std::shared_ptr<const VisibleObjects> World::visible_objects(const std::string& scan) const {
  require_scan_name(scan);
  std::lock_guard lock(visible_mutex_);  // loads are rare (once per scan) and short
  auto& entry = visible_[scan];
  if (!entry) entry = std::make_shared<const VisibleObjects>(VisibleObjects::load(root_.objects(scan)));
  return entry;
}

std::shared_ptr<const Scene> World::load(const std::string& scan) const {
  NavGraph full = cached_nav_graph(root_.connectivity(scan), scan, cache_subdir(options_.cache_dir, "graphs"));
  std::unique_ptr<NavGraph> planning;
  if (map_kind_ == MapKind::kTrainTrajectories) planning = train_map(full);
  if (!options_.with_observations) return std::make_shared<const Scene>(std::move(full), std::move(planning), ObservationStore{});
  // Read now to tell what they hold, parsed only when first used; a file that changed in
  // between is refused rather than mixed up with what the digest named.
  const auto captions = root_.captions(scan), objects = root_.objects(scan);
  std::string digest = ObservationFiles::digest_of(captions, objects);
  auto load = [captions, objects, digest, scan] {
    const ObservationFiles files = ObservationFiles::read(captions, objects);
    if (files.digest() != digest)
      throw Error("the observations of scan " + scan + " (" + captions.string() + ", " + objects.string() +
                  ") changed while it was in use");
    return files.parse();
  };
  return std::make_shared<const Scene>(std::move(full), std::move(planning), std::move(load), std::move(digest));
}

std::unique_ptr<NavGraph> World::train_map(const NavGraph& full) const {
  std::call_once(train_paths_once_, [this] {
    for (auto& path : load_r2r_paths(root_.split("train"))) train_paths_[path.scan].push_back(std::move(path.reference));
  });
  auto it = train_paths_.find(full.scan());
  if (it == train_paths_.end())
    throw Error("map train_trajectories: scan " + full.scan() + " has no path in " + root_.split("train").string());
  return std::make_unique<NavGraph>(NavGraph::from_trajectories(full, it->second));
}

}  // namespace travel
