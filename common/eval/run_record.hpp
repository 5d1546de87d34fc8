#pragma once
// One finished episode as a run's files take it: its episodes.jsonl line and its
// predictions.json entry, made once where the episode was scored (in this process, or by the
// evaluator service) and carried as they are to whoever writes the files.
#include <cstdint>
#include <string>

#include "common/domain/episode_result.hpp"
#include "common/env/world.hpp"

namespace travel {

struct RunRecord {
  uint64_t sequence = 0;  // the episode's position in its run
  std::string episode_id;
  std::string error;       // empty: the episode has a result
  std::string line;        // its episodes.jsonl line, without the newline
  std::string prediction;  // its predictions.json entry
};

// `evaluated`: a result with its metrics (evaluated_result).
RunRecord make_run_record(const World& world, const EpisodeResult& evaluated, uint64_t sequence);

}  // namespace travel
