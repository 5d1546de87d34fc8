#pragma once
// Builds the model-server backends from their `backends.<stage>` options. Every one of them
// reads the server fields of server_options.hpp (base_url, model, api_key_env, temperature,
// max_tokens, timeout_s, max_concurrency, retries, backoff_initial_ms, backoff_max_ms,
// retry_after_max_s) and
//   cache: FILE   the SQLite reply cache (default <cache dir>/model-replies.sqlite; "none": off)
// plus its own:
//   llm (landmarks):     nothing more; the embedded extractor is the fallback
//   vlm (grounding),
//   vlm (rating):        image_root (required), image_layout (equirectangular | skybox),
//                        skybox_faces ([0..5]), image_max_side (1024), jpeg_quality (85)
//   vlm (captioning):    image_root (required), image_layout, jpeg_quality, crops_per_request
//                        (8), heading_offset_deg (0), crop_width (384), crop_fov_deg (60)
//   embedding (retrieval): node_embeddings (required), text_embeddings, text_template;
//                        base_url/model only when texts are embedded by a server
// Unknown keys are errors naming their path.
#include <filesystem>
#include <memory>
#include <string>

#include <yaml-cpp/yaml.h>

#include "common/model_client/call_counters.hpp"
#include "common/model_client/server_options.hpp"
#include "common/backends/backends.hpp"
#include "common/backends/path_rater.hpp"
#include "common/backends/vlm_captioner.hpp"

namespace travel {

template <typename Stage>
struct ModelBackend {
  std::unique_ptr<Stage> backend;
  std::shared_ptr<const model::CallCounters> counters;
};

// `path` names the options in messages ("backends.grounding"); replies are kept in
// cache_dir/model-replies.sqlite unless the options' `cache` names another file or `none`
// (an empty cache_dir: none).
ModelBackend<LandmarkExtractor> make_llm_landmark_extractor(const YAML::Node& options, const std::string& path,
                                                            const std::filesystem::path& cache_dir,
                                                            std::shared_ptr<const LandmarkExtractor> fallback);
ModelBackend<Grounder> make_vlm_grounder(const YAML::Node& options, const std::string& path,
                                         const std::filesystem::path& cache_dir);
ModelBackend<PathRater> make_vlm_path_rater(const YAML::Node& options, const std::string& path,
                                            const std::filesystem::path& cache_dir);
// `travel caption`'s backend; its counters are the endpoint's (captioner.counters()).
std::unique_ptr<VlmCaptioner> make_vlm_captioner(const YAML::Node& options, const std::string& path,
                                                 const std::filesystem::path& cache_dir);
// What the captioner would ask with, read without connecting (for --estimate: no API key needed).
struct CaptionSettings {
  model::ServerOptions server;
  CaptionOptions caption;
};
CaptionSettings read_caption_settings(const YAML::Node& options, const std::string& path);
ModelBackend<Retriever> make_embedding_retriever(const YAML::Node& options, const std::string& path,
                                                 const std::filesystem::path& cache_dir);

}  // namespace travel
