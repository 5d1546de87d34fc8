// Observation files of a scan (observations/captions/<scan>.json and objects/<scan>.json):
// ObservationStore::parse, the decoder behind ObservationStore::load, with its caption-text
// parser. Input: captions JSON, a NUL byte, objects JSON (no NUL: captions only; a leading NUL:
// objects only). Bad input: travel::Error.
#include <cstring>
#include <optional>

#include "bench/fuzz/harness_support.hpp"
#include "common/core/error.hpp"
#include "common/env/observations.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  travel::fuzz::quiet_logs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto text = travel::fuzz::bytes(data, size);
  std::optional<std::string_view> captions = text, objects;
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    captions = text.substr(0, nul);
    objects = text.substr(nul + 1);
    if (captions->empty()) captions.reset();
  }
  try {
    const auto store = travel::ObservationStore::parse(captions, "<captions>", objects, "<objects>");
    if (const auto* node = store.find("bed_1"); node && node->has_captions) TRAVEL_FUZZ_CHECK(captions.has_value());
  } catch (const travel::Error&) {
  }
  return 0;
}
