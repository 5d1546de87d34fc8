#pragma once
// A host's caches: where they live and how a file of one is stored.
#include <filesystem>
#include <string>
#include <string_view>

namespace travel {

// $TRAVEL_CACHE_DIR or ~/.cache/travel-cpp: the GloVe vectors setup.sh converts, model replies,
// term indexes and blocks, graphs, length priors.
std::filesystem::path default_cache_dir();

// A stored cache file's bytes into `bytes` (reusing its capacity); false when there is none or
// it cannot be read, which for a cache only means it is built again.
bool read_cache_file(const std::filesystem::path& file, std::string& bytes);

// Written under a temporary name and renamed, so a reader never sees half a file and a mapping
// never sees its file change. Failures (a read-only cache, a full disk) are logged naming
// `what` and otherwise ignored (false returned): a cache that cannot be written is rebuilt
// next time.
bool store_cache_file(const std::filesystem::path& file, std::string_view bytes, const std::string& what);

}  // namespace travel
