#pragma once
// Scans' parsed connectivity kept on disk in binary, by the connectivity file's bytes: every
// process that holds scans (the grounding and retrieval workers, paths, the evaluator, an
// in-process run) needs the graphs, and the JSON spells out N x N unobstructed flags (val
// seen's 56 scans: 15 MB, ~0.13 s to parse per process).
//
//   <cache_dir>/<key>.graph   key: a hash of the format and the file's bytes
//
// Layout (little-endian, as written): char[8] "TRVLGRF1", uint64 viewpoints, uint64 edges; per
// viewpoint uint32 id length and the id's bytes; per viewpoint 3 doubles of position; per edge
// 2 uint32 viewpoint indices. A file that does not decode to exactly that is parsed anew and
// replaced (store_cache_file).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "common/env/connectivity_json.hpp"
#include "common/env/nav_graph.hpp"

namespace travel {

std::string encode_connectivity(const ConnectivityGraph& graph);
std::optional<ConnectivityGraph> decode_connectivity(std::string_view bytes);

// NavGraph::from_connectivity through the cache (empty cache_dir: none); the same errors for a
// bad file (nothing is stored for it).
NavGraph cached_nav_graph(const std::filesystem::path& file, const std::string& scan,
                          const std::filesystem::path& cache_dir);

}  // namespace travel
