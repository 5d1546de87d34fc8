#pragma once
// The R2R results format that the R2R evaluation and the leaderboards take:
//   [{"instr_id": "<path_id>_<k>", "trajectory": [[viewpoint_id, heading, elevation], ...]}, ...]
// one entry per episode, its chosen path of the first repeat, one point per viewpoint. A point's
// heading is the direction of travel into that viewpoint in the simulator's frame (radians in
// [0, 2 pi), 0 towards +y, clockwise towards +x); the start keeps the episode's heading;
// elevation 0. A failed episode is its start alone.
//
// A REVERIE episode's entry (instr_id "<path_id>_<objId>_<k>") also has "predObjId": the object
// it points at from its stop, kNoObject when it points at none (or failed).
#include <string>

#include <nlohmann/json.hpp>

#include "common/domain/types.hpp"
#include "common/env/nav_graph.hpp"
#include "common/env/world.hpp"

namespace travel {

inline constexpr int kNoObject = -1;  // REVERIE's predObjId of an agent that points at nothing

nlohmann::json prediction_of(const NavGraph& graph, const std::string& instr_id, const Path& path, double start_heading);

// The entry of one episodes.jsonl record, on the world's full graphs.
nlohmann::json prediction_of_record(const World& world, const nlohmann::json& record);

}  // namespace travel
