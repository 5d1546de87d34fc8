#pragma once
// Where the bundled demo world lies (data/demo, made by setup.sh), and why a test that reads it
// cannot run here.
#include <filesystem>
#include <string>

#ifndef TRAVEL_SOURCE_DIR
#error "TRAVEL_SOURCE_DIR must name the source tree"
#endif

namespace travel::testing {

inline std::filesystem::path demo_root() { return std::filesystem::path(TRAVEL_SOURCE_DIR) / "data" / "demo"; }
// "" when it is there; otherwise the reason, for GTEST_SKIP.
inline std::string demo_world_missing() {
  if (std::filesystem::exists(demo_root())) return "";
  return "no demo world at " + demo_root().string() + " (python3 tools/demo_world/make_demo_world.py data/demo)";
}

}  // namespace travel::testing
