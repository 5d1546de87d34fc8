#pragma once
// One line of episodes.jsonl.
#include <nlohmann/json.hpp>

#include "common/domain/episode_result.hpp"

namespace travel {

nlohmann::json result_to_json(const EpisodeResult& result);

// The `usage` of a line: the model counts of every stage together (calls, http_requests,
// retries, failures, prompt_tokens, completion_tokens, cache_hits, cache_misses,
// malformed_replies, fallbacks), landmark_fallback, grounding_cells_naive, grounding_nodes,
// grounding_calls, and `stages`: the same model counts by stage.
nlohmann::json usage_to_json(const EpisodeResult& result);

// A record's start: its "start", else (a record from before it had one) its reference's first.
std::string record_start(const nlohmann::json& record);

}  // namespace travel
