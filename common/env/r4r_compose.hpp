#pragma once
// R4R (Jain et al., ACL 2019, "Stay on the Path"): R2R paths joined in pairs, so that a path is
// about twice as long and its shortest route to the goal is usually not the path. The published
// rule (google-research/r4r, r4r_generate_data.py), per scan: for every ordered pair (A, B) of
// distinct entries of the scan, in file order, whose shortest distance from A's last viewpoint
// to B's first is at most `max_distance` metres, one path
//   path         A without its last viewpoint + the shortest route from A's last to B's first
//                + B without its first
//   distance     A's distance + that route's metres + B's distance
//   instructions every A instruction followed by every B instruction (|A| x |B|, the two texts
//                concatenated as they are, as the published files have them)
//   heading      A's
//   path_id      its index in the output (0, 1, ...), so `<path_id>_<k>` episode ids are unique
// plus the published extras: shortest_path and shortest_path_distance (A's start to B's end),
// first_path_id and second_path_id. Scans come in the order of their first entry in the file.
// The published script does not skip the pair (A, A); on R2R no such pair is within 3 m (its
// paths are longer), and here it is skipped: a path does not follow itself.
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "common/env/nav_graph.hpp"

namespace travel {

struct R4rSet {
  nlohmann::json paths = nlohmann::json::array();  // R2R-format entries
  size_t instructions = 0;
  size_t filtered_by_distance = 0;  // ordered pairs whose joint is farther than max_distance
};

// `r2r` is an R2R file's array (`source` names it in errors); `graph_of(scan)` gives a scan's
// navigation graph. Throws travel::Error naming the entry (index and path_id) of a missing or
// mistyped field, a path of fewer than two viewpoints, or a viewpoint not in its scan's graph.
R4rSet compose_r4r(const nlohmann::json& r2r, const std::string& source,
                   const std::function<const NavGraph&(const std::string&)>& graph_of, double max_distance = 3.0);

}  // namespace travel
