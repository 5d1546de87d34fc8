#include "common/env/task.hpp"

#include "common/core/error.hpp"

namespace travel {

Task parse_task(const std::string& text) {
  if (text == "r2r") return Task::kR2R;
  if (text == "reverie") return Task::kReverie;
  throw Error("task '" + text + "' is not one of: r2r, reverie");
}

std::string to_string(Task task) { return task == Task::kReverie ? "reverie" : "r2r"; }

}  // namespace travel
