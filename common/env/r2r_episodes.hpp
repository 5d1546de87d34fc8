#pragma once
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "common/domain/episode.hpp"

namespace travel {

// Reads an R2R JSON file (an array of paths, each with "instructions"). An empty `scans` keeps
// every scan. An entry with "start" instead of "path", or a "path" of its start alone, has no
// reference (Episode::has_reference). Throws travel::Error naming the file and the offending entry,
// also for an episode id a file holds twice.
//
// A REVERIE file has the same shape with "objId" (the target object) and "id" ("<path_id>_<objId>")
// in each entry; its episodes are Task::kReverie, with ids "<path_id>_<objId>_<instruction index>"
// as REVERIE's evaluation names them. `task` unset: the file's first entry tells (it has "objId"
// or not); set: every entry must be of that task (an R2R read of an entry with "objId" is refused,
// naming the entry, and so is a REVERIE entry without it or whose "id" is not its path_id and objId).
std::vector<Episode> load_r2r_episodes(const std::filesystem::path& file, const std::set<std::string>& scans = {},
                                       std::optional<Task> task = {});

// Ground-truth paths of a file, one per R2R path (not per instruction), for building the
// paper's train-trajectory maps.
std::vector<Episode> load_r2r_paths(const std::filesystem::path& file, const std::set<std::string>& scans = {});

// The same from JSON text; `source` stands for the file in error messages.
std::vector<Episode> parse_r2r_episodes(std::string_view json_text, const std::string& source,
                                        const std::set<std::string>& scans = {}, std::optional<Task> task = {});
std::vector<Episode> parse_r2r_paths(std::string_view json_text, const std::string& source,
                                     const std::set<std::string>& scans = {});

}  // namespace travel
