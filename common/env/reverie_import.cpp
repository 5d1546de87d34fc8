#include "common/env/reverie_import.hpp"

#include <algorithm>
#include <vector>

#include "common/core/error.hpp"
#include "common/core/file_bytes.hpp"

namespace travel {

namespace {

nlohmann::json one_object(const std::string& where, const std::string& id, const nlohmann::json& original) {
  const std::string object = where + ", object " + id;
  int number = 0;
  try {
    size_t used = 0;
    number = std::stoi(id, &used);
    if (used != id.size()) throw Error("");
  } catch (const std::exception&) {
    throw Error(object + ": the object id is not a number");
  }
  if (!original.is_object() || !original.contains("name") || !original["name"].is_string() ||
      !original.contains("visible_pos") || !original["visible_pos"].is_array() || !original.contains("bbox2d") ||
      !original["bbox2d"].is_array())
    throw Error(object + " has no \"name\", \"visible_pos\" and \"bbox2d\"");
  if (original["visible_pos"].size() != original["bbox2d"].size())
    throw Error(object + " has " + std::to_string(original["visible_pos"].size()) + " views but " +
                std::to_string(original["bbox2d"].size()) + " boxes");
  return {{"id", number}, {"name", original["name"]}, {"views", original["visible_pos"]}, {"boxes", original["bbox2d"]}};
}

}  // namespace

std::map<std::string, nlohmann::json> import_reverie_bboxes(const std::filesystem::path& bbox_dir) {
  if (!std::filesystem::is_directory(bbox_dir)) throw Error(bbox_dir.string() + " is not a directory (REVERIE's BBox folder)");
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(bbox_dir))
    if (entry.is_regular_file() && entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::map<std::string, nlohmann::json> per_scan;
  for (const auto& file : files) {
    const std::string stem = file.stem().string();
    const auto underscore = stem.find('_');
    if (underscore == std::string::npos || underscore == 0 || underscore + 1 == stem.size())
      throw Error(file.string() + ": the name is not <scan>_<viewpoint>.json");
    const std::string scan = stem.substr(0, underscore);
    nlohmann::json content;
    try {
      content = nlohmann::json::parse(read_file_bytes(file));
    } catch (const nlohmann::json::parse_error& e) {
      throw Error(file.string() + " is not JSON (at byte " + std::to_string(e.byte) + ")");
    }
    if (!content.is_object()) throw Error(file.string() + " is not an object of viewpoints");
    auto& scan_objects = per_scan.try_emplace(scan, nlohmann::json::object()).first->second;
    for (const auto& [viewpoint, objects] : content.items()) {
      const std::string where = file.string() + ", viewpoint " + viewpoint;
      if (!objects.is_object()) throw Error(where + " is not an object of objects");
      std::vector<nlohmann::json> list;
      for (const auto& [id, original] : objects.items()) list.push_back(one_object(where, id, original));
      std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a["id"] < b["id"]; });
      scan_objects[viewpoint] = list;
    }
  }
  return per_scan;
}

}  // namespace travel
