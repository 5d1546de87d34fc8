#include "common/env/observations.hpp"

#include <sstream>

#include "common/core/error.hpp"
#include "common/core/file_bytes.hpp"
#include "common/core/json_file.hpp"
#include "common/core/stable_hash.hpp"

namespace travel {

namespace {

bool read_into_if_present(const std::filesystem::path& file, std::string& bytes) {
  if (!std::filesystem::exists(file)) return false;
  read_file_bytes(file, bytes);
  return true;
}

std::optional<std::string> read_if_present(const std::filesystem::path& file) {
  std::string bytes;
  if (!read_into_if_present(file, bytes)) return std::nullopt;
  return bytes;
}

std::string digest_of_bytes(const std::string* captions, const std::string* objects) {
  return fast_content_hash({"observation files 2", captions ? "captions" : "-", captions ? *captions : "",
                            objects ? "objects" : "-", objects ? *objects : ""});
}


// "down: a hallway" -> ("down", "a hallway")
bool split_field(const std::string& line, std::string& key, std::string& value) {
  const auto colon = line.find(':');
  if (colon == std::string::npos) return false;
  key = line.substr(0, colon);
  value = line.substr(colon + 1);
  while (!value.empty() && value.front() == ' ') value.erase(value.begin());
  return true;
}

}  // namespace

std::array<CaptionSector, 8> ObservationStore::parse_captions(const std::string& text) {
  std::array<CaptionSector, 8> sectors;
  std::istringstream in(text);
  std::string line;
  int sector = -1;
  int seen = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line.rfind("heading ", 0) == 0) {
      int from = -1;
      if (std::sscanf(line.c_str(), "heading %d", &from) != 1 || from % 45 != 0 || from < 0 || from >= 360)
        throw Error("caption line '" + line + "' is not 'heading <0..315 step 45> - <to>:'");
      sector = from / 45;
      ++seen;
      continue;
    }
    std::string key, value;
    if (sector < 0 || !split_field(line, key, value)) throw Error("caption line '" + line + "' has no heading sector");
    if (key == "down") sectors[sector].down = value;
    else if (key == "middle") sectors[sector].middle = value;
    else if (key == "top") sectors[sector].top = value;
    else throw Error("caption line '" + line + "' is not down/middle/top");
  }
  if (seen == 0) throw Error("captions have no 'heading' sectors");
  return sectors;
}

void ObservationStore::add_captions(const nlohmann::json& doc, const std::string& source) {
  if (!doc.is_object()) throw Error(source + ": expected an object {viewpoint: captions}");
  for (const auto& [vp, text] : doc.items()) {
    if (!text.is_string()) throw Error(source + ": viewpoint " + vp + ": captions must be a string");
    try {
      auto& node = nodes_[vp];
      node.captions = parse_captions(text.get<std::string>());
      node.has_captions = true;
    } catch (const Error& e) {
      throw Error(source + ": viewpoint " + vp + ": " + e.what());
    }
  }
}

void ObservationStore::add_objects(const nlohmann::json& doc, const std::string& source) {
  if (!doc.is_object()) throw Error(source + ": expected an object {viewpoint: [objects]}");
  for (const auto& [vp, list] : doc.items()) {
    try {
      auto& node = nodes_[vp];
      for (const auto& o : list) {
        ObjectSighting s;
        const std::string where = source + ": viewpoint " + vp + ": object";
        if (o.contains("id")) s.id = json_int(o["id"], where + " field 'id'");
        s.name = o.at("name").get<std::string>();
        if (o.contains("views"))
          for (const auto& view : o["views"]) s.views.push_back(json_int(view, where + " " + s.name + ": field 'views'"));
        if (o.contains("boxes")) {
          const std::string boxes = where + " " + s.name + ": field 'boxes'";
          for (const auto& box : o["boxes"]) {
            if (!box.is_array() || box.size() != 4) throw Error(boxes + ": a box is not [x, y, width, height]");
            s.boxes.push_back({json_int(box[0], boxes), json_int(box[1], boxes), json_int(box[2], boxes),
                               json_int(box[3], boxes)});
          }
          if (s.boxes.size() != s.views.size())
            throw Error(boxes + ": " + std::to_string(s.boxes.size()) + " boxes for " + std::to_string(s.views.size()) +
                        " views");
        }
        node.objects.push_back(std::move(s));
      }
    } catch (const nlohmann::json::exception& e) {
      throw Error(source + ": viewpoint " + vp + ": " + e.what());
    }
  }
}

ObservationFiles ObservationFiles::read(const std::filesystem::path& captions_file,
                                        const std::filesystem::path& objects_file) {
  return {captions_file, objects_file, read_if_present(captions_file), read_if_present(objects_file)};
}

std::string ObservationFiles::digest() const {
  return digest_of_bytes(captions ? &*captions : nullptr, objects ? &*objects : nullptr);
}

std::string ObservationFiles::digest_of(const std::filesystem::path& captions_file,
                                        const std::filesystem::path& objects_file) {
  thread_local std::string captions, objects;
  const bool has_captions = read_into_if_present(captions_file, captions);
  const bool has_objects = read_into_if_present(objects_file, objects);
  return digest_of_bytes(has_captions ? &captions : nullptr, has_objects ? &objects : nullptr);
}

ObservationStore ObservationFiles::parse() const {
  return ObservationStore::parse(captions, captions_path.string(), objects, objects_path.string());
}

ObservationStore ObservationStore::load(const std::filesystem::path& captions_file,
                                        const std::filesystem::path& objects_file) {
  ObservationStore store;
  if (std::filesystem::exists(captions_file)) store.add_captions(read_json_file(captions_file), captions_file.string());
  if (std::filesystem::exists(objects_file)) store.add_objects(read_json_file(objects_file), objects_file.string());
  return store;
}

ObservationStore ObservationStore::parse(std::optional<std::string_view> captions_json, const std::string& captions_source,
                                         std::optional<std::string_view> objects_json, const std::string& objects_source) {
  ObservationStore store;
  if (captions_json) store.add_captions(parse_json_text(*captions_json, captions_source), captions_source);
  if (objects_json) store.add_objects(parse_json_text(*objects_json, objects_source), objects_source);
  return store;
}

const NodeObservation* ObservationStore::find(const ViewpointId& id) const {
  auto it = nodes_.find(id);
  return it == nodes_.end() ? nullptr : &it->second;
}

}  // namespace travel
