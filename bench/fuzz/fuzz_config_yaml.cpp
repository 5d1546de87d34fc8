// Run configurations (configs/*.yaml): parse_config, the decoder behind load_config.
// Bad input: travel::Error naming the key.
#include "bench/fuzz/harness_support.hpp"
#include "common/config/config.hpp"
#include "common/core/error.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  travel::fuzz::quiet_logs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const travel::Config config = travel::parse_config(std::string(travel::fuzz::bytes(data, size)), "<fuzz>.yaml");
    TRAVEL_FUZZ_CHECK(config.method.top_k >= 1 && config.method.repeats >= 1);
  } catch (const travel::Error&) {
  }
  return 0;
}
