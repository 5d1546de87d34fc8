#include "common/env/r2r_episodes.hpp"

#include <map>

#include "common/core/error.hpp"
#include "common/core/json_file.hpp"

namespace travel {

namespace {

// The task a file's entries are read as: the one asked for, else the first entry's fields.
Task file_task(const nlohmann::json& doc, std::optional<Task> task) {
  if (task) return *task;
  return !doc.empty() && doc[0].is_object() && doc[0].contains("objId") ? Task::kReverie : Task::kR2R;
}

// REVERIE's target and its episode ids' stem "<path_id>_<objId>".
std::string read_target(const nlohmann::json& entry, const std::string& where, Episode& base) {
  if (!entry.contains("objId"))
    throw Error(where + ": no field 'objId' (the target object), which every entry of a REVERIE file has");
  base.target_object = json_int(entry.at("objId"), where + ": field 'objId'");
  const std::string stem = std::to_string(base.path_id) + "_" + std::to_string(base.target_object);
  if (entry.contains("id") && entry.at("id") != nlohmann::json(stem))
    throw Error(where + ": field 'id' is " + entry.at("id").dump() + ", not " + stem +
                " (its path_id and objId, as REVERIE's evaluation names it)");
  return stem;
}

std::vector<Episode> from_json(const nlohmann::json& doc, const std::string& source, const std::set<std::string>& scans,
                               bool per_instruction, std::optional<Task> asked) {
  if (!doc.is_array()) throw Error(source + ": expected a JSON array of R2R paths");
  const Task task = file_task(doc, asked);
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
      base.task = task;
      base.scan = entry.at("scan").get<std::string>();
      if (!scans.empty() && !scans.count(base.scan)) continue;
      base.path_id = json_int(entry.at("path_id"), where + ": field 'path_id'");
      where += " (path_id " + std::to_string(base.path_id) + ")";
      std::string stem = std::to_string(base.path_id);
      if (task == Task::kReverie)
        stem = read_target(entry, where, base);
      else if (entry.contains("objId"))
        throw Error(where + ": has 'objId', a REVERIE field; read a REVERIE file as REVERIE (--task reverie)");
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
        base.id = stem;
        claim(base.id, i, where);
        episodes.push_back(std::move(base));
        continue;
      }
      for (size_t k = 0; k < instructions.size(); ++k) {
        Episode e = base;
        e.instruction_index = static_cast<int>(k);
        e.id = stem + "_" + std::to_string(k);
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

std::vector<Episode> load_r2r_episodes(const std::filesystem::path& file, const std::set<std::string>& scans,
                                       std::optional<Task> task) {
  return from_json(read_json_file(file), file.string(), scans, true, task);
}

std::vector<Episode> load_r2r_paths(const std::filesystem::path& file, const std::set<std::string>& scans) {
  return from_json(read_json_file(file), file.string(), scans, false, {});
}

std::vector<Episode> parse_r2r_episodes(std::string_view json_text, const std::string& source,
                                        const std::set<std::string>& scans, std::optional<Task> task) {
  return from_json(parse_json_text(json_text, source), source, scans, true, task);
}

std::vector<Episode> parse_r2r_paths(std::string_view json_text, const std::string& source,
                                     const std::set<std::string>& scans) {
  return from_json(parse_json_text(json_text, source), source, scans, false, {});
}

}  // namespace travel
