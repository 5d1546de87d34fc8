#include "common/method/room_evidence.hpp"

#include <charconv>
#include <sstream>

#include "common/core/cache_file.hpp"
#include "common/core/error.hpp"
#include "common/core/stable_hash.hpp"

namespace travel {

namespace {

// Bump when room_counts counts differently.
constexpr std::string_view kFormat = "travel-rooms 1";

}  // namespace

// Lines: the header "<format> <key>", then "<viewpoint>\t<count>,<count>,..." per viewpoint
// (kRoomKinds counts), then "end".
std::string encode_scene_rooms(const SceneRooms& rooms, const std::string& key) {
  std::ostringstream out;
  out << kFormat << ' ' << key << '\n';
  for (const auto& [viewpoint, counts] : rooms) {
    out << viewpoint << '\t';
    for (size_t k = 0; k < counts.size(); ++k) out << (k ? "," : "") << static_cast<int>(counts[k]);
    out << '\n';
  }
  out << "end\n";
  return out.str();
}

std::optional<SceneRooms> decode_scene_rooms(std::string_view text, const std::string& key) {
  const std::string header = std::string(kFormat) + " " + key + "\n";
  if (!text.starts_with(header)) return std::nullopt;
  text.remove_prefix(header.size());
  SceneRooms rooms;
  while (!text.empty()) {
    const size_t end = text.find('\n');
    if (end == std::string_view::npos) return std::nullopt;
    const std::string_view line = text.substr(0, end);
    text.remove_prefix(end + 1);
    if (line == "end") return text.empty() ? std::make_optional(std::move(rooms)) : std::nullopt;
    const size_t tab = line.find('\t');
    if (tab == std::string_view::npos || tab == 0) return std::nullopt;
    RoomCounts counts{};
    const char* at = line.data() + tab + 1;
    const char* const last = line.data() + line.size();
    for (size_t k = 0; k < counts.size(); ++k) {
      int value = -1;
      const auto [next, error] = std::from_chars(at, last, value);
      if (error != std::errc() || value < 0 || value > 24) return std::nullopt;
      counts[k] = static_cast<uint8_t>(value);
      at = next;
      if (k + 1 < counts.size() && (at == last || *at++ != ',')) return std::nullopt;
    }
    if (at != last) return std::nullopt;
    rooms.emplace(std::string(line.substr(0, tab)), counts);
  }
  return std::nullopt;  // no "end": a torn file
}

std::shared_ptr<const SceneRooms> RoomEvidence::of(const Scene& scene) const {
  const std::string& digest = scene.observations_digest();
  {
    std::lock_guard lock(mutex_);
    const auto it = scenes_.find(scene.scan());
    if (it != scenes_.end() && it->second.first == digest) return it->second.second;
  }
  const std::string key = fast_content_hash({kFormat, digest});
  auto rooms = std::make_shared<const SceneRooms>(read_or_build_cache(
      cache_dir_, scene.scan() + "-" + key + ".rooms", "room counts",
      [&] {
        SceneRooms built;
        for (const auto& id : scene.full_graph().ids())
          if (const NodeObservation* observation = scene.observations().find(id); observation && observation->has_captions)
            built.emplace(id, room_counts(*observation));
        return built;
      },
      [&](std::string_view text) { return decode_scene_rooms(text, key); },
      [&](const SceneRooms& built) { return encode_scene_rooms(built, key); }));
  std::lock_guard lock(mutex_);
  scenes_[scene.scan()] = {digest, rooms};
  return rooms;
}

void RoomEvidence::add_to(const Scene& scene, const std::string& room, double weight,
                          std::vector<double>& node_scores) const {
  const size_t kind = room_kind_index(room);
  const auto& ids = scene.planning_map().ids();
  if (node_scores.size() != ids.size())
    throw Error("room evidence: " + std::to_string(node_scores.size()) + " node scores for the " +
                std::to_string(ids.size()) + " nodes of the planning map of " + scene.scan());
  const auto rooms = of(scene);
  for (size_t i = 0; i < ids.size(); ++i)
    if (const auto it = rooms->find(ids[i]); it != rooms->end()) node_scores[i] += weight * room_evidence(it->second[kind]);
}

}  // namespace travel
