#pragma once
// REVERIE's per-viewpoint object annotations (`tasks/REVERIE/data/BBox/<scan>_<viewpoint>.json`
// of its repository: {viewpoint: {object_id: {"name", "visible_pos": [view], "bbox2d": [[x, y,
// w, h]], ...}}}) regrouped into this project's objects format, one file per scan:
// {viewpoint: [{"id": int, "name", "views", "boxes"}]}, objects in ascending id order.
#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace travel {

// Per scan, the objects file's JSON. Throws travel::Error naming the file (and object) at fault:
// a name that is not <scan>_<viewpoint>.json, text that is not JSON, an object without its
// fields, views and boxes of different lengths.
std::map<std::string, nlohmann::json> import_reverie_bboxes(const std::filesystem::path& bbox_dir);

}  // namespace travel
