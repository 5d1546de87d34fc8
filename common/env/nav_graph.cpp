#include "common/env/nav_graph.hpp"

#include <algorithm>
#include <limits>
#include <queue>

#include "common/core/error.hpp"
#include "common/core/file_bytes.hpp"
#include "common/env/connectivity_json.hpp"

namespace travel {

NavGraph::NavGraph(std::string scan, std::vector<ViewpointId> ids, std::vector<Eigen::Vector3d> positions,
                   const std::vector<std::pair<int, int>>& edges)
    : scan_(std::move(scan)),
      ids_(std::move(ids)),
      positions_(std::move(positions)),
      adjacency_(ids_.size()),
      distances_(std::make_unique<DistanceTable>(ids_.size())) {
  if (positions_.size() != ids_.size()) throw Error("NavGraph " + scan_ + ": ids and positions differ in size");
  for (int i = 0; i < size(); ++i) {
    if (!index_.emplace(ids_[i], i).second) throw Error("NavGraph " + scan_ + ": duplicate viewpoint " + ids_[i]);
  }
  for (auto [a, b] : edges) {
    if (a < 0 || b < 0 || a >= size() || b >= size() || a == b) continue;
    adjacency_[a].push_back(b);
    adjacency_[b].push_back(a);
  }
  for (auto& n : adjacency_) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
}

NavGraph NavGraph::from_connectivity(const std::filesystem::path& file, const std::string& scan) {
  thread_local std::string bytes;  // a world loads many scans: one buffer, no fresh pages each
  read_file_bytes(file, bytes);
  return parse_connectivity(bytes, file.string(), scan);
}

NavGraph NavGraph::parse_connectivity(std::string_view json_text, const std::string& source, const std::string& scan) {
  ConnectivityGraph graph = parse_connectivity_json(json_text, source);
  return NavGraph(scan, std::move(graph.ids), std::move(graph.positions), graph.edges);
}

NavGraph NavGraph::from_trajectories(const NavGraph& full, const std::vector<Path>& trajectories) {
  std::vector<ViewpointId> ids;
  std::vector<Eigen::Vector3d> positions;
  std::unordered_map<ViewpointId, int> seen;
  std::vector<std::pair<int, int>> edges;
  for (const Path& path : trajectories) {
    int previous = -1;
    for (const ViewpointId& vp : path) {
      const int in_full = full.index_of(vp);
      if (in_full < 0) throw Error("train trajectory visits viewpoint " + vp + " not in scan " + full.scan());
      auto [it, inserted] = seen.emplace(vp, static_cast<int>(ids.size()));
      if (inserted) {
        ids.push_back(vp);
        positions.push_back(full.position(in_full));
      }
      if (previous >= 0) edges.emplace_back(previous, it->second);
      previous = it->second;
    }
  }
  return NavGraph(full.scan(), std::move(ids), std::move(positions), edges);
}

int NavGraph::index_of(const ViewpointId& id) const {
  auto it = index_.find(id);
  return it == index_.end() ? -1 : it->second;
}

int NavGraph::require_index(const ViewpointId& id) const {
  const int i = index_of(id);
  if (i < 0) throw Error("viewpoint " + id + " is not in the navigation graph of scan " + scan_);
  return i;
}

double NavGraph::distance(const ViewpointId& a, const ViewpointId& b) const {
  return distance(require_index(a), require_index(b));
}

const std::vector<double>& NavGraph::distances_from(int start) const {
  const auto s = static_cast<size_t>(start);
  std::call_once(distances_->once[s], [this, start, s] { distances_->rows[s] = dijkstra(start, nullptr); });
  return distances_->rows[s];
}

std::vector<double> NavGraph::dijkstra(int start, std::vector<int>* parent) const {
  std::vector<double> row(ids_.size(), std::numeric_limits<double>::infinity());
  if (parent) parent->assign(ids_.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  row[static_cast<size_t>(start)] = 0.0;
  queue.emplace(0.0, start);
  while (!queue.empty()) {
    auto [d, u] = queue.top();
    queue.pop();
    if (d > row[u]) continue;
    for (int v : adjacency_[u]) {
      const double nd = d + (positions_[u] - positions_[v]).norm();
      if (nd < row[v]) {
        row[v] = nd;
        if (parent) (*parent)[v] = u;
        queue.emplace(nd, v);
      }
    }
  }
  return row;
}

NavGraph::RouteTree NavGraph::shortest_routes(int start) const {
  RouteTree tree;
  tree.start = start;
  dijkstra(start, &tree.parent);
  tree.hops.assign(ids_.size(), -1);
  tree.hops[start] = 0;
  std::vector<int> chain;
  for (int v = 0; v < size(); ++v) {
    chain.clear();
    int u = v;
    for (; tree.hops[u] < 0 && tree.parent[u] >= 0; u = tree.parent[u]) chain.push_back(u);
    if (tree.hops[u] < 0) continue;  // unreachable
    for (auto w = chain.rbegin(); w != chain.rend(); ++w) tree.hops[*w] = tree.hops[tree.parent[*w]] + 1;
  }
  return tree;
}

NavGraph::RouteTree NavGraph::bfs(int start) const {
  RouteTree tree;
  tree.start = start;
  tree.parent.assign(ids_.size(), -1);
  tree.hops.assign(ids_.size(), -1);
  std::queue<int> frontier;
  tree.hops[start] = 0;
  frontier.push(start);
  while (!frontier.empty()) {
    const int u = frontier.front();
    frontier.pop();
    for (int v : adjacency_[u]) {
      if (tree.hops[v] >= 0) continue;
      tree.hops[v] = tree.hops[u] + 1;
      tree.parent[v] = u;
      frontier.push(v);
    }
  }
  return tree;
}

Path NavGraph::path_to(const RouteTree& tree, int goal) const {
  if (goal < 0 || goal >= size() || tree.hops[goal] < 0) return {};
  Path path;
  for (int v = goal; v >= 0; v = tree.parent[v]) path.push_back(ids_[v]);
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace travel
