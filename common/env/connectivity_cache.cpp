#include "common/env/connectivity_cache.hpp"

#include <cstdint>
#include <cstring>

#include "common/core/cache_file.hpp"
#include "common/core/file_bytes.hpp"
#include "common/core/stable_hash.hpp"

namespace travel {

namespace {

constexpr std::string_view kMagic = "TRVLGRF1";

template <typename T>
void put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// Reads from a byte string, failing (not throwing) past its end.
class Cursor {
 public:
  explicit Cursor(std::string_view bytes) : rest_(bytes) {}
  template <typename T>
  bool get(T& value) {
    if (rest_.size() < sizeof value) return false;
    std::memcpy(&value, rest_.data(), sizeof value);
    rest_.remove_prefix(sizeof value);
    return true;
  }
  bool get(size_t size, std::string_view& bytes) {
    if (rest_.size() < size) return false;
    bytes = rest_.substr(0, size);
    rest_.remove_prefix(size);
    return true;
  }
  size_t left() const { return rest_.size(); }

 private:
  std::string_view rest_;
};

}  // namespace

std::string encode_connectivity(const ConnectivityGraph& graph) {
  std::string out(kMagic);
  put<uint64_t>(out, graph.ids.size());
  put<uint64_t>(out, graph.edges.size());
  for (const auto& id : graph.ids) {
    put<uint32_t>(out, static_cast<uint32_t>(id.size()));
    out += id;
  }
  for (const auto& p : graph.positions)
    for (int k = 0; k < 3; ++k) put<double>(out, p[k]);
  for (const auto& [a, b] : graph.edges) {
    put<uint32_t>(out, static_cast<uint32_t>(a));
    put<uint32_t>(out, static_cast<uint32_t>(b));
  }
  return out;
}

std::optional<ConnectivityGraph> decode_connectivity(std::string_view bytes) {
  if (!bytes.starts_with(kMagic)) return std::nullopt;
  Cursor in(bytes.substr(kMagic.size()));
  uint64_t viewpoints = 0, edges = 0;
  if (!in.get(viewpoints) || !in.get(edges)) return std::nullopt;
  // Every viewpoint takes at least 4 + 24 bytes and every edge 8: a count the file cannot hold
  // is refused before anything is allocated for it.
  if (viewpoints > in.left() / 28 || edges > in.left() / 8) return std::nullopt;
  ConnectivityGraph graph;
  graph.ids.reserve(viewpoints);
  for (uint64_t i = 0; i < viewpoints; ++i) {
    uint32_t size = 0;
    std::string_view id;
    if (!in.get(size) || !in.get(size, id)) return std::nullopt;
    graph.ids.emplace_back(id);
  }
  graph.positions.resize(viewpoints);
  for (auto& p : graph.positions)
    for (int k = 0; k < 3; ++k)
      if (!in.get(p[k])) return std::nullopt;
  graph.edges.reserve(edges);
  for (uint64_t e = 0; e < edges; ++e) {
    uint32_t a = 0, b = 0;
    if (!in.get(a) || !in.get(b) || a >= viewpoints || b >= viewpoints) return std::nullopt;
    graph.edges.emplace_back(static_cast<int>(a), static_cast<int>(b));
  }
  if (in.left() != 0) return std::nullopt;
  return graph;
}

NavGraph cached_nav_graph(const std::filesystem::path& file, const std::string& scan,
                          const std::filesystem::path& cache_dir) {
  thread_local std::string bytes;  // a world loads many scans: one buffer each
  read_file_bytes(file, bytes);
  ConnectivityGraph graph = read_or_build_cache(
      cache_dir, fast_content_hash({kMagic, bytes}) + ".graph", "graph",
      [&] { return parse_connectivity_json(bytes, file.string()); }, decode_connectivity, encode_connectivity);
  return NavGraph(scan, std::move(graph.ids), std::move(graph.positions), graph.edges);
}

}  // namespace travel
