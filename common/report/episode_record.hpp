#pragma once
// One line of a run's episodes.jsonl, as the report reads it back.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/domain/types.hpp"

namespace travel::report {

struct EpisodeRecord {
  std::string id, scan, instruction;
  std::vector<std::string> landmarks;
  std::vector<std::pair<ViewpointId, double>> goals;  // retrieved, best first
  std::vector<Path> hypotheses;                       // the kept ones
  std::vector<std::vector<std::vector<double>>> grounding;  // per hypothesis: landmarks x path nodes
  std::vector<double> scores;                               // per hypothesis
  int chosen = -1;  // first repeat: index into hypotheses, -1 = stayed at the start
  Path chosen_path;  // empty for an episode in error
  Path reference;
  std::optional<double> ndtw, sr, spl, ne;  // first repeat; absent for an episode in error
  std::string error, note;
  // REVERIE: the target the method read, the target's objId and the object it pointed at (-1 none).
  bool object_goal = false;
  std::string target;
  int target_object = -1, pointed_object = -1;

  bool ok() const { return error.empty(); }
  // "success" (SR 1), "failure" (SR 0) or "error".
  std::string outcome() const;
  // The grounding of the chosen hypothesis (landmarks x chosen path nodes); null if none.
  const std::vector<std::vector<double>>* chosen_grounding() const;
};

// One record (a line's JSON); throws nlohmann's errors on a missing or mistyped field.
EpisodeRecord parse_episode_record(const nlohmann::json& record);

// Throws travel::Error naming the file, line and field at fault.
std::vector<EpisodeRecord> read_episode_records(const std::filesystem::path& episodes_jsonl);

}  // namespace travel::report
