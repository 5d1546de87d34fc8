#pragma once
#include <string>

#include "common/domain/types.hpp"

namespace travel {

// The benchmark an episode comes from, which says how it is scored.
enum class Task {
  kR2R,      // follow the route: success within 3 m of the reference's goal
  kReverie,  // find the object: success when the target object is visible from the stop
};

// One (path, instruction) pair of R2R, or one (path, target object, instruction) of REVERIE.
struct Episode {
  std::string id;  // R2R "<path_id>_<instruction index>"; REVERIE "<path_id>_<objId>_<instruction index>"
  std::string scan;
  int path_id = 0;
  int instruction_index = 0;
  std::string instruction;
  double heading = 0.0;  // radians, the simulator's absolute heading at the start
  Path reference;        // ground-truth path; reference.front() is the start
  // false: only the start is known (reference holds it alone): the episode is navigated like
  // any other and has no metrics.
  bool has_reference = true;
  Task task = Task::kR2R;
  // REVERIE: the target's objId in the scan's objects, the benchmark's answer key. Only the
  // scoring reads it, never the method. -1 for R2R.
  int target_object = -1;
};

}  // namespace travel
