#pragma once
// Storing a file of a host's caches (the term index, the term blocks): written under a
// temporary name and renamed, so a reader never sees half a file and a mapping never sees its
// file change. Failures (a read-only cache, a full disk) are logged naming `what` and otherwise
// ignored: a cache that cannot be written is rebuilt next time.
#include <filesystem>
#include <string>
#include <string_view>

namespace travel {

void store_cache_file(const std::filesystem::path& file, std::string_view bytes, const std::string& what);

}  // namespace travel
