#pragma once
// The room counts (room_cues.hpp) of every viewpoint of a scene, counted once per process and
// kept on disk by the observations they come from:
//
//   <cache_dir>/<scan>-<key>.rooms   key: a hash of the format and Scene::observations_digest()
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/env/scene.hpp"
#include "common/method/room_cues.hpp"

namespace travel {

using SceneRooms = std::unordered_map<ViewpointId, RoomCounts>;  // viewpoints with captions

std::string encode_scene_rooms(const SceneRooms& rooms, const std::string& key);
std::optional<SceneRooms> decode_scene_rooms(std::string_view text, const std::string& key);

class RoomEvidence {
 public:
  explicit RoomEvidence(std::filesystem::path cache_dir) : cache_dir_(std::move(cache_dir)) {}  // empty: not kept

  // Throws what reading the scene's observations throws.
  std::shared_ptr<const SceneRooms> of(const Scene& scene) const;
  // Adds weight x room_evidence(captions naming `room`) of each planning-map node to its score
  // (`node_scores` in map order); throws travel::Error naming an unknown room.
  void add_to(const Scene& scene, const std::string& room, double weight, std::vector<double>& node_scores) const;

 private:
  std::filesystem::path cache_dir_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::pair<std::string, std::shared_ptr<const SceneRooms>>> scenes_;  // by scan
};

}  // namespace travel
