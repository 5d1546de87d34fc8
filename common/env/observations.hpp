#pragma once
// What the agent perceives at each viewpoint of a scan. Today: captions of the panorama and
// annotated objects; new kinds (images, embeddings) become new fields of NodeObservation.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "common/domain/types.hpp"

namespace travel {

// One 45-degree heading sector of the panorama: sector s covers absolute headings
// [45*s, 45*(s+1)) degrees, captioned looking down, level and up.
struct CaptionSector {
  std::string down;
  std::string middle;
  std::string top;
};

// An annotated object within 3 m; `views` are R2R's 36 discretized views
// (index = 12 * elevation_row + heading_step; rows down, level, up; 30 degrees apart).
struct ObjectSighting {
  int id = 0;
  std::string name;
  std::vector<int> views;
  // boxes[i]: its 2-D box [x, y, width, height] in view views[i], pixels of a 640 x 480 image
  // (empty where the file gives none).
  std::vector<std::array<int, 4>> boxes;
};

struct NodeObservation {
  bool has_captions = false;
  std::array<CaptionSector, 8> captions;
  std::vector<ObjectSighting> objects;
};

class ObservationStore;

// A scan's observation files as bytes (nullopt where a file is absent): read once to tell
// what they hold (digest) without parsing them.
struct ObservationFiles {
  std::filesystem::path captions_path, objects_path;
  std::optional<std::string> captions, objects;

  // Throws travel::Error naming the file when one exists but cannot be read.
  static ObservationFiles read(const std::filesystem::path& captions_file, const std::filesystem::path& objects_file);
  // A content hash of both files' bytes (and which are absent).
  std::string digest() const;
  // read(captions_file, objects_file).digest(), through buffers the thread keeps for the next scan.
  static std::string digest_of(const std::filesystem::path& captions_file, const std::filesystem::path& objects_file);
  ObservationStore parse() const;
};

class ObservationStore {
 public:
  ObservationStore() = default;
  // Reads captions and objects for one scan; either file may be absent (then that kind is
  // empty); a malformed file throws travel::Error naming the file and viewpoint.
  static ObservationStore load(const std::filesystem::path& captions_file,
                               const std::filesystem::path& objects_file);
  // The same from JSON texts (nullopt: that kind is absent); the sources stand for the files
  // in error messages.
  static ObservationStore parse(std::optional<std::string_view> captions_json, const std::string& captions_source,
                                std::optional<std::string_view> objects_json, const std::string& objects_source);

  // nullptr where nothing was observed at the viewpoint.
  const NodeObservation* find(const ViewpointId& id) const;
  NodeObservation& at(const ViewpointId& id) { return nodes_[id]; }
  size_t size() const { return nodes_.size(); }
  // Every observed viewpoint, in no particular order.
  const std::unordered_map<ViewpointId, NodeObservation>& nodes() const { return nodes_; }

  // Parses the captions text of one viewpoint ("heading 0 - 45:\ndown: ...\nmiddle: ...").
  // Throws travel::Error (without file context) if it does not have that shape.
  static std::array<CaptionSector, 8> parse_captions(const std::string& text);

 private:
  void add_captions(const nlohmann::json& doc, const std::string& source);
  void add_objects(const nlohmann::json& doc, const std::string& source);

  std::unordered_map<ViewpointId, NodeObservation> nodes_;
};

}  // namespace travel
