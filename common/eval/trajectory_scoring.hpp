#pragma once
// Scores any agent's trajectories with this project's metrics (`travel eval`): a results file in
// the R2R format ([{"instr_id", "trajectory": [[viewpoint, heading, elevation], ...]}, ...]) or
// this project's episodes.jsonl (each line's `chosen`, or its start for a failed episode), against
// the episodes of a split. Semantics of the R2R evaluation: consecutive repeats of a viewpoint
// (turning in place) count once; a trajectory must start at the episode's start and step only
// between neighbours of the navigation graph. A REVERIE entry also gives the object it points at,
// `predObjId` (the results format) or `pointed_object` (episodes.jsonl); without it the entry
// points at nothing (RGS 0).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/domain/episode.hpp"
#include "common/domain/episode_result.hpp"
#include "common/domain/types.hpp"
#include "common/env/world.hpp"
#include "common/method/method_options.hpp"

namespace travel {

struct Trajectory {
  std::string instr_id;
  Path path;
  size_t entry = 0;  // its position in the file (0-based entry, or line - 1 of episodes.jsonl)
  std::optional<int> pointed_object;  // REVERIE's predObjId
};

// Throws travel::Error naming the file and the byte offset (not JSON), the entry (not an
// {"instr_id", "trajectory"} object), or both entries of an instr_id given twice.
std::vector<Trajectory> read_trajectories(const std::filesystem::path& file);

struct ScoredTrajectories {
  std::vector<EpisodeResult> results;    // one per episode of the split, in its order
  std::vector<std::string> missing;      // episodes with no trajectory: scored as never moved
  std::vector<std::string> unknown;      // instr_ids that are no episode of the split
};

// A trajectory that does not start at its episode's start, names a viewpoint outside the scan
// or steps between viewpoints that are not neighbours becomes an error record naming the entry
// and the step, scored as never moved, as is a missing one. `options` gives success_ndtw; one
// repeat per episode.
ScoredTrajectories score_trajectories(const World& world, const std::vector<Episode>& episodes,
                                      const std::vector<Trajectory>& trajectories, const MethodOptions& options);

}  // namespace travel
