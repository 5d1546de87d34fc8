#include "common/env/r2r_episodes.hpp"

#include <map>

#include "common/core/error.hpp"
#include "common/core/json_file.hpp"

namespace travel {

namespace {

std::vector<Episode> from_json(const nlohmann::json& doc, const std::string& source, const std::set<std::string>& scans,
                               bool per_instruction) {
  if (!doc.is_array()) throw Error(source + ": expected a JSON array of R2R paths");
  std::vector<Episode> episodes;
  // Every episode id once per file: a repeated one would be two episodes with one result
  // (REVERIE's files repeat path_id), so the second is refused naming both entries.
  std::map<std::string, size_t> entry_of_id;
  const auto claim = [&](const std::string& id, size_t i, const std::string& where) {
    const auto [it, fresh] = entry_of_id.emplace(id, i);
    if (!fresh)
      throw Error(where + ": duplicate episode id '" + id + "' (already that of entry " + std::to_string(it->second) +
                  "); every episode id must be unique in a file");
  };
  for (size_t i = 0; i < doc.size(); ++i) {
    const auto& entry = doc[i];
    std::string where = source + ": entry " + std::to_string(i);
    try {
      Episode base;
      base.scan = entry.at("scan").get<std::string>();
      if (!scans.empty() && !scans.count(base.scan)) continue;
      base.path_id = json_int(entry.at("path_id"), where + ": field 'path_id'");
      where += " (path_id " + std::to_string(base.path_id) + ")";
      base.heading = entry.value("heading", 0.0);
      if (entry.contains("start")) {
        if (entry.contains("path")) throw Error(where + ": give 'path' or 'start', not both");
        const std::string start = entry.at("start").get<std::string>();
        if (start.empty()) throw Error(where + ": field 'start' is empty");
        base.reference = {start};
      } else {
        base.reference = entry.at("path").get<Path>();
        if (base.reference.empty()) throw Error(where + ": field 'path' is empty (give its start at least)");
      }
      base.has_reference = base.reference.size() > 1;
      const auto& instructions = entry.at("instructions");
      if (!instructions.is_array()) throw Error(where + ": field 'instructions' must be an array of strings");
      if (!per_instruction) {
        base.id = std::to_string(base.path_id);
        claim(base.id, i, where);
        episodes.push_back(std::move(base));
        continue;
      }
      for (size_t k = 0; k < instructions.size(); ++k) {
        Episode e = base;
        e.instruction_index = static_cast<int>(k);
        e.id = std::to_string(base.path_id) + "_" + std::to_string(k);
        e.instruction = instructions[k].get<std::string>();
        claim(e.id, i, where);
        episodes.push_back(std::move(e));
      }
    } catch (const nlohmann::json::exception& ex) {
      throw Error(where + ": " + ex.what());
    }
  }
  return episodes;
}

}  // namespace

std::vector<Episode> load_r2r_episodes(const std::filesystem::path& file, const std::set<std::string>& scans) {
  return from_json(read_json_file(file), file.string(), scans, true);
}

std::vector<Episode> load_r2r_paths(const std::filesystem::path& file, const std::set<std::string>& scans) {
  return from_json(read_json_file(file), file.string(), scans, false);
}

std::vector<Episode> parse_r2r_episodes(std::string_view json_text, const std::string& source,
                                        const std::set<std::string>& scans) {
  return from_json(parse_json_text(json_text, source), source, scans, true);
}

std::vector<Episode> parse_r2r_paths(std::string_view json_text, const std::string& source,
                                     const std::set<std::string>& scans) {
  return from_json(parse_json_text(json_text, source), source, scans, false);
}

}  // namespace travel
