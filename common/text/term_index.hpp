#pragma once
// The text half of a scene's term index (PhraseMatcher): every distinct term once, as the
// content lemmas its vector is averaged from, and per viewpoint its sources as lists of term
// ids. Building it lemmatises every caption of the scan (most of the cost of loading a scan),
// and every process that matches phrases needs it, so it is kept on disk, one file per scan and
// content, and read back by any process on the host that needs the same index:
//
//   <dir>/<scan>-<key>.terms   (key: a hash of the format version, the options that shape the
//                               index, the graph's viewpoints and Scene::observations_digest():
//                               for a World's scene, of the observation files' bytes, so a
//                               process that finds the file never parses the observations)
//
// A file that is missing, unreadable or of another key is ignored and written anew; files are
// written to a temporary name and renamed, so a reader never sees half a file.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/env/scene.hpp"

namespace travel {

struct TermIndex {
  std::vector<std::vector<std::string>> terms;  // per term, its content lemmas
  // Per viewpoint with observations, in the full graph's order: its sources' term ids.
  std::vector<std::pair<ViewpointId, std::vector<std::vector<int>>>> sources;
};

// What the index of `scene` depends on, as a hex string (options: use_captions, use_objects).
std::string term_index_key(const Scene& scene, bool use_captions, bool use_objects);

// The index stored for `scene` under `key`, or nullopt (no file, or one that does not parse).
std::optional<TermIndex> read_term_index(const std::filesystem::path& dir, const std::string& scan,
                                         const std::string& key);
// Stores it; failures (a read-only cache, a full disk) are logged and otherwise ignored.
void write_term_index(const std::filesystem::path& dir, const std::string& scan, const std::string& key,
                      const TermIndex& index);

}  // namespace travel
