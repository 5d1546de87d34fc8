#pragma once
// The tasks' names, as --task and the records spell them.
#include <string>

#include "common/domain/episode.hpp"

namespace travel {

// "r2r" | "reverie"; throws travel::Error naming the choices.
Task parse_task(const std::string& text);
std::string to_string(Task task);

}  // namespace travel
