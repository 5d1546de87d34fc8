#include "common/eval/trajectory_scoring.hpp"

#include <cstdint>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "common/core/error.hpp"
#include "common/core/file_bytes.hpp"
#include "common/eval/result_json.hpp"
#include "common/pipeline/scoring.hpp"

namespace travel {

namespace {

std::string describe_entry(const Trajectory& t) { return "entry " + std::to_string(t.entry) + " (" + t.instr_id + ")"; }

// A point is [viewpoint, heading, elevation] (or the viewpoint alone).
ViewpointId point_viewpoint(const nlohmann::json& point) {
  if (point.is_string()) return point.get<std::string>();
  if (point.is_array() && !point.empty() && point[0].is_string()) return point[0].get<std::string>();
  throw Error("a trajectory point is not [viewpoint, heading, elevation]");
}

// predObjId (or pointed_object): an integer, or null / absent for none.
std::optional<int> pointed_object_of(const nlohmann::json& entry, const char* field) {
  if (!entry.contains(field) || entry[field].is_null()) return std::nullopt;
  const auto& value = entry[field];
  if (!value.is_number_integer() || value.get<int64_t>() < INT32_MIN || value.get<int64_t>() > INT32_MAX)
    throw Error(std::string("field '") + field + "' is " + value.dump() + ", not an object id (an integer)");
  return value.get<int>();
}

std::vector<Trajectory> read_r2r_results(const std::filesystem::path& file, const std::string& text) {
  nlohmann::json list;
  try {
    list = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(file.string() + " is not JSON (at byte " + std::to_string(e.byte) + "): " + e.what());
  }
  if (!list.is_array()) throw Error(file.string() + " is not a list of {\"instr_id\", \"trajectory\"} entries");
  std::vector<Trajectory> out;
  for (size_t i = 0; i < list.size(); ++i) {
    const auto& entry = list[i];
    const std::string where = file.string() + " entry " + std::to_string(i);
    if (!entry.is_object() || !entry.contains("instr_id") || !entry.contains("trajectory") ||
        !entry["trajectory"].is_array())
      throw Error(where + " is not an {\"instr_id\", \"trajectory\": [...]} object");
    Trajectory t;
    t.instr_id = entry["instr_id"].is_string() ? entry["instr_id"].get<std::string>() : entry["instr_id"].dump();
    t.entry = i;
    try {
      for (const auto& point : entry["trajectory"]) t.path.push_back(point_viewpoint(point));
      t.pointed_object = pointed_object_of(entry, "predObjId");
    } catch (const Error& e) {
      throw Error(where + " (" + t.instr_id + "): " + e.what());
    }
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<Trajectory> read_episodes_jsonl(const std::filesystem::path& file, const std::string& text) {
  std::vector<Trajectory> out;
  std::istringstream lines(text);
  size_t number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    if (line.empty()) continue;
    try {
      const auto record = nlohmann::json::parse(line);
      Trajectory t{record.at("id").get<std::string>(), {}, number - 1, std::nullopt};
      t.path = record.at("chosen").is_null() ? Path{record_start(record)}
                                             : record.at("chosen").get<Path>();
      t.pointed_object = pointed_object_of(record, "pointed_object");
      out.push_back(std::move(t));
    } catch (const std::exception& e) {
      throw Error(file.string() + " line " + std::to_string(number) + " is not an episode record: " + e.what());
    }
  }
  return out;
}

// The path with turning in place (a viewpoint repeated) counted once, or why it is no walk of
// the episode on the scan's graph.
std::string problem_of(const NavGraph& g, const Episode& episode, const Trajectory& t, Path& walk) {
  for (const auto& vp : t.path)
    if (walk.empty() || walk.back() != vp) walk.push_back(vp);
  if (walk.empty()) return describe_entry(t) + ": the trajectory is empty";
  if (walk.front() != episode.reference.front())
    return describe_entry(t) + ": starts at " + walk.front() + ", the episode starts at " + episode.reference.front();
  for (size_t k = 0; k < walk.size(); ++k)
    if (!g.contains(walk[k]))
      return describe_entry(t) + ": step " + std::to_string(k) + ": viewpoint " + walk[k] + " is not in scan " +
             episode.scan;
  for (size_t k = 1; k < walk.size(); ++k) {
    const auto& next = g.neighbours(g.index_of(walk[k - 1]));
    if (std::find(next.begin(), next.end(), g.index_of(walk[k])) == next.end())
      return describe_entry(t) + ": step " + std::to_string(k) + ": " + walk[k - 1] + " -> " + walk[k] +
             " are not neighbours on the navigation graph";
  }
  return {};
}

}  // namespace

std::vector<Trajectory> read_trajectories(const std::filesystem::path& file) {
  const std::string text = read_file_bytes(file);
  std::vector<Trajectory> out =
      file.extension() == ".jsonl" ? read_episodes_jsonl(file, text) : read_r2r_results(file, text);
  std::unordered_map<std::string, size_t> first;
  for (const auto& t : out)
    if (const auto [it, inserted] = first.emplace(t.instr_id, t.entry); !inserted)
      throw Error(file.string() + ": instr_id " + t.instr_id + " is given twice (entries " + std::to_string(it->second) +
                  " and " + std::to_string(t.entry) + ")");
  return out;
}

ScoredTrajectories score_trajectories(const World& world, const std::vector<Episode>& episodes,
                                      const std::vector<Trajectory>& trajectories, const MethodOptions& options) {
  MethodOptions one_repeat = options;
  one_repeat.repeats = 1;
  std::unordered_map<std::string, const Trajectory*> by_id;
  for (const auto& t : trajectories) by_id[t.instr_id] = &t;
  ScoredTrajectories scored;
  std::unordered_map<std::string, bool> in_split;
  for (const auto& episode : episodes) {
    in_split[episode.id] = true;
    const auto found = by_id.find(episode.id);
    const auto failure = [&](const std::string& why) {
      scored.results.push_back(failed_as_never_moved(world, one_repeat, episode, why));
    };
    if (found == by_id.end()) {
      scored.missing.push_back(episode.id);
      failure("no trajectory for " + episode.id + " in the predictions");
      continue;
    }
    try {
      const auto scene = world.scene(episode.scan);
      validate_episode(*scene, episode);
      Path walk;
      if (const std::string problem = problem_of(scene->full_graph(), episode, *found->second, walk); !problem.empty()) {
        failure(problem);
        continue;
      }
      EpisodeResult result;
      result.episode = episode;
      Hypothesis h;
      h.goal = walk.back();
      h.path = std::move(walk);
      result.hypotheses = {std::move(h)};
      result.chosen = {0};
      result.pointed_object = found->second->pointed_object;
      evaluate_episode(world, *scene, one_repeat, result);
      scored.results.push_back(std::move(result));
    } catch (const std::exception& e) {
      failure(e.what());
    }
  }
  for (const auto& t : trajectories)
    if (!in_split.count(t.instr_id)) scored.unknown.push_back(t.instr_id);
  return scored;
}

}  // namespace travel
