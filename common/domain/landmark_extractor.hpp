#pragma once
#include <string>
#include <vector>

namespace travel {

// Step 1: the ordered landmark phrases an instruction visits ("hallway", "kitchen bar").
// Implementations must be safe to call from several threads at once.
class LandmarkExtractor {
 public:
  virtual ~LandmarkExtractor() = default;
  virtual std::vector<std::string> extract(const std::string& instruction) const = 0;
};

}  // namespace travel
