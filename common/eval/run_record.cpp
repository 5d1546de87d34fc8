#include "common/eval/run_record.hpp"

#include "common/core/error.hpp"
#include "common/eval/predictions.hpp"
#include "common/eval/result_json.hpp"

namespace travel {

RunRecord make_run_record(const World& world, const EpisodeResult& evaluated, uint64_t sequence) {
  const nlohmann::json record = result_to_json(evaluated);
  RunRecord out{sequence, evaluated.episode.id, evaluated.error, record.dump(), {}};
  try {
    out.prediction = prediction_of_record(world, record).dump();
  } catch (const std::exception& e) {
    throw Error("episode " + evaluated.episode.id + ": no prediction: " + e.what());
  }
  return out;
}

}  // namespace travel
