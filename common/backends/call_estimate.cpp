#include "common/backends/call_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/core/error.hpp"
#include "common/method/hypotheses.hpp"
#include "common/model_client/option_reader.hpp"
#include "common/model_client/panorama_images.hpp"
#include "common/model_client/server_options.hpp"
#include "common/backends/llm_landmark_extractor.hpp"
#include "common/backends/vlm_grounder.hpp"
#include "common/backends/vlm_path_rater.hpp"

namespace travel {

namespace {

int64_t text_tokens(size_t characters) { return static_cast<int64_t>((characters + 2) / 3); }

struct Prompt {
  size_t characters = 0;
  int images = 0;
};

Prompt measure(const model::Conversation& conversation) {
  Prompt p;
  for (const auto& message : conversation)
    for (const auto& part : message.content) {
      if (part.kind == model::ContentPart::Kind::kText) p.characters += part.data.size();
      else ++p.images;
    }
  return p;
}

StageEstimate priced_calls(const model::ServerOptions& server, int64_t n, const Prompt& prompt, int64_t tokens_per_image) {
  StageEstimate e;
  e.calls = n;
  e.prompt_tokens = n * (text_tokens(prompt.characters) + prompt.images * tokens_per_image);
  e.completion_tokens = n * server.max_tokens;
  e.priced = server.input_per_mtok > 0 || server.output_per_mtok > 0;
  e.cost_usd = (static_cast<double>(e.prompt_tokens) * server.input_per_mtok +
                static_cast<double>(e.completion_tokens) * server.output_per_mtok) / 1e6;
  return e;
}

// What one backend's calls cost: its server's max_tokens, pricing and images.
struct Backend {
  model::ServerOptions server;
  int images_per_node = 1;
  int64_t tokens_per_image = 0;

  static Backend read(const BackendConfig& config, const std::string& path, bool images) {
    model::OptionReader reader(config.options, path, config.kind);
    Backend b;
    b.server = model::read_server_options(reader);
    if (!images) return b;
    const std::string layout = reader.get<std::string>("image_layout", "equirectangular");
    const int side = reader.get<int>("image_max_side", model::PanoramaImageOptions{}.max_side);
    const bool skybox = model::parse_image_layout(layout) == model::ImageLayout::kSkybox;
    b.images_per_node =
        skybox ? static_cast<int>(reader.get<std::vector<int>>("skybox_faces", model::PanoramaImageOptions{}.skybox_faces).size()) : 1;
    // An image is shrunk to image_max_side at most: an equirectangular panorama is 2:1, a face square.
    b.tokens_per_image = skybox ? image_tokens(side, side) : image_tokens(side, side / 2);
    return b;
  }

  StageEstimate calls(int64_t n, const Prompt& prompt) const { return priced_calls(server, n, prompt, tokens_per_image); }
};

size_t words(const std::string& text) {
  std::istringstream in(text);
  size_t n = 0;
  for (std::string w; in >> w;) ++n;
  return n;
}

}  // namespace

StageEstimate& StageEstimate::operator+=(const StageEstimate& o) {
  calls += o.calls;
  prompt_tokens += o.prompt_tokens;
  completion_tokens += o.completion_tokens;
  cost_usd += o.cost_usd;
  priced = priced || o.priced;
  return *this;
}

StageEstimate CallEstimate::total() const {
  StageEstimate t;
  for (const auto& [stage, e] : stages) t += e;
  return t;
}

StageEstimate estimate_captioning(const model::ServerOptions& server, const CaptionOptions& options, int64_t viewpoints) {
  StageEstimate total;
  for (const auto& views : caption_requests(options.crops_per_request)) {
    const Prompt prompt = measure(VlmCaptioner::prompt(views, std::vector<std::string>(views.size())));
    total += priced_calls(server, viewpoints, prompt, image_tokens(options.view.width, options.view.height));
  }
  return total;
}

bool asks_a_server(const BackendConfig& b) {
  if (b.kind == "embedding") return b.options.IsMap() && b.options["base_url"].IsDefined();  // else tables on disk
  return b.kind != "embedded" && b.kind != "none";
}

int64_t image_tokens(int width, int height) {
  double w = width, h = height;
  const double fit = std::min(1.0, 2048.0 / std::max(w, h));
  w *= fit;
  h *= fit;
  const double shortest = std::min(1.0, 768.0 / std::min(w, h));
  w *= shortest;
  h *= shortest;
  const int64_t tiles = static_cast<int64_t>(std::ceil(w / 512) * std::ceil(h / 512));
  const int64_t patches = static_cast<int64_t>(std::ceil(width / 28.0) * std::ceil(height / 28.0));
  return std::max(170 * tiles + 85, patches);
}

CallEstimate estimate_calls(const Config& config, const World& world, const std::vector<Episode>& episodes) {
  CallEstimate out;
  const bool rating = config.method.ranking == Ranking::kRating;
  const bool all_nodes = config.method.hypotheses == HypothesisMode::kAllNodes;
  std::optional<Backend> landmarks, retrieval, grounding, rater;
  if (asks_a_server(config.landmarks)) landmarks = Backend::read(config.landmarks, "backends.landmarks", false);
  if (asks_a_server(config.retrieval)) retrieval = Backend::read(config.retrieval, "backends.retrieval", false);
  if (!rating && asks_a_server(config.grounding)) grounding = Backend::read(config.grounding, "backends.grounding", true);
  if (rating && asks_a_server(config.rating)) rater = Backend::read(config.rating, "backends.rating", true);

  for (const auto& episode : episodes) {
    ++out.episodes;
    const std::string& instruction = episode.instruction;
    if (landmarks) out.stages["landmarks"] += landmarks->calls(1, measure(LlmLandmarkExtractor::prompt(instruction)));
    if (retrieval) {
      StageEstimate texts = retrieval->calls(static_cast<int64_t>(words(instruction)), {instruction.size(), 0});
      texts.completion_tokens = 0;  // an embedding has no completion
      texts.cost_usd = static_cast<double>(texts.prompt_tokens) * retrieval->server.input_per_mtok / 1e6;
      out.stages["retrieval"] += texts;
    }
    if (!grounding && !rater) continue;
    const NavGraph& map = world.scene(episode.scan)->planning_map();
    const int start = episode.reference.empty() ? -1 : map.index_of(episode.reference.front());
    if (start < 0) {
      ++out.skipped;
      continue;
    }

    const auto tree = route_tree(map, start, config.method.routes);
    int eccentricity = 0;
    int64_t within_reach = 0, within_hops = 0;
    for (const int hops : tree.hops) {
      if (hops < 0) continue;
      eccentricity = std::max(eccentricity, hops);
      ++within_reach;
      within_hops += hops <= config.method.max_hops;
    }
    int64_t hypotheses = all_nodes ? within_hops : std::min<int64_t>(config.method.top_k, within_reach);
    int path_nodes = 1 + (all_nodes ? std::min(config.method.max_hops, eccentricity) : eccentricity);
    // Waypoints (all_nodes): each landmark but the last (at most one per word) names up to
    // `waypoints` of them, each with a hypothesis per node it reaches, of two legs of at most
    // max_hops; such a path can reach any node the start reaches.
    const int waypoints = all_nodes ? config.method.waypoints : 0;
    if (waypoints > 0) {
      hypotheses += static_cast<int64_t>(words(instruction)) * waypoints * within_reach;
      path_nodes = 1 + 2 * config.method.max_hops;
    }
    if (grounding) {
      const int64_t nodes = waypoints > 0 ? within_reach
                            : all_nodes   ? within_hops
                                          : std::min<int64_t>(within_reach, 1 + hypotheses * eccentricity);
      const auto prompt = VlmGrounder::prompt({instruction}, std::vector<std::string>(grounding->images_per_node));
      out.stages["grounding"] += grounding->calls(nodes, measure(prompt));
    }
    if (rater) {
      std::vector<std::vector<std::string>> node_images(static_cast<size_t>(path_nodes),
                                                        std::vector<std::string>(rater->images_per_node));
      const auto prompt = VlmPathRater::prompt(instruction, {instruction}, node_images);
      out.stages["rating"] += rater->calls(hypotheses, measure(prompt));
    }
  }
  return out;
}

}  // namespace travel
