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
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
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

// The cache file of a scan's index under `key`, and its text (written and read by
// read_or_build_cache); decoding gives nullopt for text that does not parse or has another key.
std::string term_index_file_name(const std::string& scan, const std::string& key);
std::string encode_term_index(const TermIndex& index, const std::string& key);
std::optional<TermIndex> decode_term_index(std::string_view text, const std::string& key);

}  // namespace travel
