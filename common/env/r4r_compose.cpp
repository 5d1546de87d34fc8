#include "common/env/r4r_compose.hpp"

#include <map>
#include <vector>

#include "common/core/error.hpp"
#include "common/core/json_file.hpp"

namespace travel {

namespace {

// One R2R path as the rule reads it, its viewpoints as indices into its scan's graph.
struct Leg {
  const nlohmann::json* entry = nullptr;
  int path_id = 0;
  std::vector<int> path;
  double distance = 0.0;
  std::vector<std::string> instructions;
};

Leg read_leg(const nlohmann::json& entry, const NavGraph& graph, const std::string& where_in) {
  std::string where = where_in;
  Leg leg;
  leg.entry = &entry;
  try {
    leg.path_id = json_int(entry.at("path_id"), where + ": field 'path_id'");
    where += " (path_id " + std::to_string(leg.path_id) + ")";
    if (!entry.contains("path"))
      throw Error(where + ": has no 'path' (R4R joins walked paths; an entry with 'start' alone has none)");
    const auto& path = entry.at("path");
    if (!path.is_array() || path.size() < 2) throw Error(where + ": field 'path' must list at least two viewpoints");
    for (const auto& vp : path) {
      const std::string id = vp.get<std::string>();
      const int index = graph.index_of(id);
      if (index < 0) throw Error(where + ": viewpoint " + id + " is not in the connectivity of scan " + graph.scan());
      leg.path.push_back(index);
    }
    const auto& distance = entry.at("distance");
    if (!distance.is_number()) throw Error(where + ": field 'distance' must be a number");
    leg.distance = distance.get<double>();
    if (!entry.at("heading").is_number()) throw Error(where + ": field 'heading' must be a number");
    const auto& instructions = entry.at("instructions");
    if (!instructions.is_array() || instructions.empty())
      throw Error(where + ": field 'instructions' must be a non-empty array of strings");
    for (const auto& text : instructions) leg.instructions.push_back(text.get<std::string>());
  } catch (const nlohmann::json::exception& ex) {
    throw Error(where + ": " + ex.what());
  }
  return leg;
}

}  // namespace

R4rSet compose_r4r(const nlohmann::json& r2r, const std::string& source,
                   const std::function<const NavGraph&(const std::string&)>& graph_of, double max_distance) {
  if (!r2r.is_array()) throw Error(source + ": expected a JSON array of R2R paths");
  // Scans in the order of their first entry, each with its entries in file order.
  std::vector<std::string> scans;
  std::map<std::string, std::vector<size_t>> entries_of;
  for (size_t i = 0; i < r2r.size(); ++i) {
    const auto& entry = r2r[i];
    const auto scan = entry.is_object() ? entry.find("scan") : entry.end();
    if (!entry.is_object() || scan == entry.end() || !scan->is_string())
      throw Error(source + ": entry " + std::to_string(i) + ": field 'scan' must be a string");
    auto& list = entries_of[scan->get<std::string>()];
    if (list.empty()) scans.push_back(scan->get<std::string>());
    list.push_back(i);
  }
  R4rSet set;
  for (const std::string& scan : scans) {
    const NavGraph& graph = graph_of(scan);
    std::vector<Leg> legs;
    for (size_t i : entries_of[scan]) legs.push_back(read_leg(r2r[i], graph, source + ": entry " + std::to_string(i)));
    for (const Leg& a : legs) {
      const int joint_from = a.path.back();
      const NavGraph::RouteTree from_a_end = graph.shortest_routes(joint_from);
      const NavGraph::RouteTree from_a_start = graph.shortest_routes(a.path.front());
      for (const Leg& b : legs) {
        if (&a == &b) continue;
        const int joint_to = b.path.front();
        const double joint = graph.distance(joint_from, joint_to);
        if (!(joint <= max_distance)) {
          ++set.filtered_by_distance;
          continue;
        }
        Path path;
        for (size_t k = 0; k + 1 < a.path.size(); ++k) path.push_back(graph.id(a.path[k]));
        for (auto& vp : graph.path_to(from_a_end, joint_to)) path.push_back(std::move(vp));
        for (size_t k = 1; k < b.path.size(); ++k) path.push_back(graph.id(b.path[k]));
        nlohmann::json instructions = nlohmann::json::array();
        for (const auto& x : a.instructions)
          for (const auto& y : b.instructions) instructions.push_back(x + y);
        set.instructions += instructions.size();
        nlohmann::json out;
        out["scan"] = scan;
        out["path_id"] = set.paths.size();
        out["path"] = std::move(path);
        out["distance"] = a.distance + joint + b.distance;
        out["heading"] = a.entry->at("heading");
        out["instructions"] = std::move(instructions);
        out["shortest_path"] = graph.path_to(from_a_start, b.path.back());
        out["shortest_path_distance"] = graph.distance(a.path.front(), b.path.back());
        out["first_path_id"] = a.path_id;
        out["second_path_id"] = b.path_id;
        set.paths.push_back(std::move(out));
      }
    }
  }
  return set;
}

}  // namespace travel
