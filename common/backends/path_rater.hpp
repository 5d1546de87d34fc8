#pragma once
// Approach II of the paper: instead of aligning landmarks with a grounding matrix, a
// vision-language model rates how well each whole path hypothesis follows the instruction,
// and the best-rated hypothesis wins (ties broken like alignment scores). Implementations
// must be safe to call from several threads at once.
#include <string>
#include <vector>

#include "common/domain/types.hpp"
#include "common/env/scene.hpp"

namespace travel {

class PathRater {
 public:
  virtual ~PathRater() = default;
  // 1 (the path does not follow the instruction) to 5 (it follows it exactly).
  virtual double rate(const Scene& scene, const std::string& instruction, const std::vector<std::string>& landmarks,
                      const Path& path) const = 0;
};

}  // namespace travel
