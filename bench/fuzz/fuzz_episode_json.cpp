// R2R episode files (r2r/R2R_<split>.json): parse_r2r_episodes and parse_r2r_paths, the
// decoders behind load_r2r_episodes / load_r2r_paths. Bad input: travel::Error.
#include <cstdio>

#include "bench/fuzz/harness_support.hpp"
#include "common/core/error.hpp"
#include "common/env/r2r_episodes.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  travel::fuzz::quiet_logs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto text = travel::fuzz::bytes(data, size);
  try {
    for (const auto& e : travel::parse_r2r_episodes(text, "<fuzz>")) {
      TRAVEL_FUZZ_CHECK(!e.reference.empty());
      TRAVEL_FUZZ_CHECK(e.id == std::to_string(e.path_id) + "_" + std::to_string(e.instruction_index));
    }
  } catch (const travel::Error&) {
  }
  try {
    for (const auto& e : travel::parse_r2r_paths(text, "<fuzz>", {"demo_house"})) {
      TRAVEL_FUZZ_CHECK(!e.reference.empty());
      TRAVEL_FUZZ_CHECK(e.scan == "demo_house");
    }
  } catch (const travel::Error&) {
  }
  return 0;
}
