#pragma once
// `travel data check`: whether a data root holds every part a run on a split reads, each part
// parsed as a run would, and where a missing part comes from.
#include <string>
#include <vector>

#include "common/env/data_root.hpp"

namespace travel {

struct DataPart {
  enum class State { kFound, kMissing, kMalformed };
  std::string name;    // "episodes", "train paths", "connectivity", "captions", "objects"
  State state = State::kFound;
  std::string detail;  // counts when found; what is missing or the first parse error
  std::string source;  // for a missing part: where the public original lives, which folder it goes into
};

const char* to_string(DataPart::State state);

// The split's episodes file, R2R train (the default ranking's length prior, map
// train_trajectories), then connectivity, captions and objects of every scan of the split.
// Task::kReverie: the split's episodes are reverie/REVERIE_<split>.json (R2R train is still
// checked: the default ranking's length prior reads it).
std::vector<DataPart> check_data_root(const DataRoot& root, const std::string& split, Task task = Task::kR2R);

}  // namespace travel
