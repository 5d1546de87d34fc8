#pragma once
// A host's caches: where they live and how a file of one is stored.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace travel {

// $TRAVEL_CACHE_DIR or ~/.cache/travel-cpp: the GloVe vectors setup.sh converts, model replies,
// term indexes and blocks, graphs, length priors.
std::filesystem::path default_cache_dir();

// The folder of one kind of cache ("graphs") in `cache_dir`; empty where cache_dir is empty
// (nothing kept).
std::filesystem::path cache_subdir(const std::filesystem::path& cache_dir, std::string_view kind);

// A stored cache file's bytes into `bytes` (reusing its capacity); false when there is none or
// it cannot be read, which for a cache only means it is built again.
bool read_cache_file(const std::filesystem::path& file, std::string& bytes);

// Written under a temporary name and renamed, so a reader never sees half a file and a mapping
// never sees its file change. Failures (a read-only cache, a full disk) are logged naming
// `what` and otherwise ignored (false returned): a cache that cannot be written is rebuilt
// next time.
bool store_cache_file(const std::filesystem::path& file, std::string_view bytes, const std::string& what);

// The value kept in `dir` / `name` (a name made from everything the value depends on) when
// `decode(bytes)` accepts that file, else `build()`, then stored as `encode(value)`. An empty
// `dir` keeps nothing: build() every time.
template <typename Build, typename Decode, typename Encode>
auto read_or_build_cache(const std::filesystem::path& dir, const std::string& name, const std::string& what,
                         Build&& build, Decode&& decode, Encode&& encode) -> decltype(build()) {
  if (dir.empty()) return build();
  const auto file = dir / name;
  std::string stored;
  if (read_cache_file(file, stored))
    if (auto value = decode(std::string_view(stored))) return std::move(*value);
  auto value = build();
  store_cache_file(file, encode(value), what);
  return value;
}

}  // namespace travel
