#pragma once
// `travel run --estimate` (and `travel caption --estimate`): what a run would ask its model servers at most, worked out from the
// config, the map and the instructions alone (nothing is asked). Per stage that asks a server:
//   landmarks (llm):        one call per episode;
//   retrieval (embedding):  one text embedding per landmark, at most one per instruction word;
//   grounding (vlm):        one call per node grounded: at most 1 + top_k x the start's
//                           eccentricity in hops (top_k hypotheses), or every node within
//                           max_hops of the start (all_nodes; with waypoints every node the
//                           start reaches), each with all the landmarks;
//   rating (vlm):           one call per hypothesis, with every node's images of its path.
// Tokens: the stages' own prompts, with the instruction standing for its landmarks (a
// landmark is a phrase of it), at 3 characters a token; each image as the larger of OpenAI's
// high-detail tiles (170 per 512-pixel tile + 85) and 28-pixel patches, at image_max_side;
// every reply max_tokens long; no cache hits, no lazy grounding, no retries.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/config/config.hpp"
#include "common/domain/episode.hpp"
#include "common/env/world.hpp"
#include "common/model_client/server_options.hpp"
#include "common/backends/vlm_captioner.hpp"

namespace travel {

struct StageEstimate {
  int64_t calls = 0;
  int64_t prompt_tokens = 0;
  int64_t completion_tokens = 0;
  double cost_usd = 0;  // at the backend's pricing (0 when it names none)
  bool priced = false;

  StageEstimate& operator+=(const StageEstimate& other);
};

struct CallEstimate {
  std::map<std::string, StageEstimate> stages;  // only those that ask a server
  int episodes = 0;
  int skipped = 0;  // episodes whose start is not on the planning map: nothing grounded or rated
  StageEstimate total() const;
};

// Throws travel::Error naming a backend option at fault or a scan that cannot be loaded.
CallEstimate estimate_calls(const Config& config, const World& world, const std::vector<Episode>& episodes);

// `travel caption --estimate`: requests_per_viewpoint calls per viewpoint, each with its crops
// (at crop_width) and its prompt, every reply max_tokens long, no cache hits.
StageEstimate estimate_captioning(const model::ServerOptions& server, const CaptionOptions& options, int64_t viewpoints);

// Whether a backend asks a model server (llm, vlm, an embedding server) rather than answering
// from this host (embedded, none, embedding tables on disk).
bool asks_a_server(const BackendConfig& backend);

// The image tokens of one width x height image (the larger of the two accountings above).
int64_t image_tokens(int width, int height);

}  // namespace travel
