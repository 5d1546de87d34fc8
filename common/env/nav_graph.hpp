#pragma once
// A scan's navigation graph: viewpoints with positions and undirected edges with Euclidean
// length. It owns its data and cannot be copied by accident (move it instead).
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/domain/types.hpp"

namespace travel {

class NavGraph {
 public:
  // Reads `<scan>_connectivity.json`: included viewpoints only, an edge where `unobstructed` is
  // true and both ends are included. Throws travel::Error naming the file and entry at fault.
  static NavGraph from_connectivity(const std::filesystem::path& file, const std::string& scan);
  // The same from JSON text; `source` stands for the file in error messages.
  static NavGraph parse_connectivity(std::string_view json_text, const std::string& source, const std::string& scan);

  // The paper's map: the nodes are the viewpoints visited by `trajectories` (in first-visit
  // order), the edges the consecutive pairs, with positions and lengths taken from `full`.
  static NavGraph from_trajectories(const NavGraph& full, const std::vector<Path>& trajectories);

  // Builds a graph directly (tests, the demo world): edges are index pairs.
  NavGraph(std::string scan, std::vector<ViewpointId> ids, std::vector<Eigen::Vector3d> positions,
           const std::vector<std::pair<int, int>>& edges);

  NavGraph(NavGraph&&) noexcept = default;
  NavGraph& operator=(NavGraph&&) noexcept = default;
  NavGraph(const NavGraph&) = delete;
  NavGraph& operator=(const NavGraph&) = delete;

  const std::string& scan() const { return scan_; }
  int size() const { return static_cast<int>(ids_.size()); }
  bool contains(const ViewpointId& id) const { return index_.count(id) > 0; }
  // -1 where the viewpoint is not in the graph.
  int index_of(const ViewpointId& id) const;
  // Throws travel::Error naming the viewpoint and scan where it is not in the graph.
  int require_index(const ViewpointId& id) const;
  const ViewpointId& id(int i) const { return ids_[i]; }
  const std::vector<ViewpointId>& ids() const { return ids_; }
  const Eigen::Vector3d& position(int i) const { return positions_[i]; }
  // Neighbours in ascending index order, so every traversal is deterministic.
  const std::vector<int>& neighbours(int i) const { return adjacency_[i]; }

  // Geodesic distance in metres (shortest path over Euclidean edge lengths); +inf if unreachable.
  // Each start's distances to every node are computed at its first call (only the metrics need
  // them, from the nodes of predicted and reference paths).
  double distance(int a, int b) const { return distances_from(a)[static_cast<size_t>(b)]; }
  double distance(const ViewpointId& a, const ViewpointId& b) const;

  // A route from `start` to every node: parent[i] is i's predecessor on its route (-1 for the
  // start and for unreachable nodes), hops[i] the route's steps (-1 if unreachable).
  struct RouteTree {
    int start = -1;
    std::vector<int> parent;
    std::vector<int> hops;
  };
  // The shortest routes in metres (Dijkstra over Euclidean edge lengths), the routes R2R's
  // reference paths take. Of equally long routes, the one settled from the lower node index
  // first wins, so the tree is deterministic.
  RouteTree shortest_routes(int start) const;
  // The routes of fewest steps (breadth-first, unit edge weights); of equally few, the one found
  // first when neighbours are visited in ascending index order.
  RouteTree bfs(int start) const;
  // The viewpoints from the tree's start to `goal`, both included; empty if unreachable.
  Path path_to(const RouteTree& tree, int goal) const;

 private:
  struct DistanceTable {
    explicit DistanceTable(size_t nodes) : once(new std::once_flag[nodes]), rows(nodes) {}
    std::unique_ptr<std::once_flag[]> once;  // per start
    std::vector<std::vector<double>> rows;   // per start, filled at its first use
  };
  const std::vector<double>& distances_from(int start) const;
  // Dijkstra from `start`: metres to every node, and each node's predecessor where `parent` is set.
  std::vector<double> dijkstra(int start, std::vector<int>* parent) const;

  std::string scan_;
  std::vector<ViewpointId> ids_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<std::vector<int>> adjacency_;
  std::unordered_map<ViewpointId, int> index_;
  std::unique_ptr<DistanceTable> distances_;
};

}  // namespace travel
