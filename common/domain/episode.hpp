#pragma once
#include <string>

#include "common/domain/types.hpp"

namespace travel {

// One R2R (path, instruction) pair.
struct Episode {
  std::string id;  // "<path_id>_<instruction index>"
  std::string scan;
  int path_id = 0;
  int instruction_index = 0;
  std::string instruction;
  double heading = 0.0;  // radians, the simulator's absolute heading at the start
  Path reference;        // ground-truth path; reference.front() is the start
  // false: only the start is known (reference holds it alone): the episode is navigated like
  // any other and has no metrics.
  bool has_reference = true;
};

}  // namespace travel
