#include "common/backends/model_backends.hpp"

#include "common/config/config.hpp"
#include "common/model_client/option_reader.hpp"
#include "common/model_client/panorama_images.hpp"
#include "common/backends/embedding_retriever.hpp"
#include "common/backends/llm_landmark_extractor.hpp"
#include "common/backends/vlm_captioner.hpp"
#include "common/backends/vlm_grounder.hpp"
#include "common/backends/vlm_path_rater.hpp"

namespace travel {

namespace {

std::shared_ptr<const model::ReplyCache> read_cache(model::OptionReader& reader, const std::filesystem::path& cache_dir) {
  const std::string file =
      reader.get<std::string>("cache", cache_dir.empty() ? "none" : (cache_dir / "model-replies.sqlite").string());
  if (file == "none") return nullptr;
  return std::make_shared<const model::ReplyCache>(model::expand_home(file));
}

// `stage` names the endpoint's counts in an episode's usage ("grounding").
std::shared_ptr<const model::ModelEndpoint> read_endpoint(model::OptionReader& reader, const std::string& backend,
                                                          const std::string& stage,
                                                          const std::filesystem::path& cache_dir) {
  model::ServerOptions server = model::read_server_options(reader);
  return std::make_shared<const model::ModelEndpoint>(backend, std::move(server), read_cache(reader, cache_dir), stage);
}

// `whole_panoramas`: the images go to the model as they are (shrunk), so the faces sent and
// the size are options; the captioner renders crops of its own instead.
model::PanoramaImageOptions read_image_options(model::OptionReader& reader, bool whole_panoramas) {
  model::PanoramaImageOptions o;
  o.image_root = model::expand_home(reader.require<std::string>("image_root"));
  const std::string layout = reader.get<std::string>("image_layout", "equirectangular");
  if (whole_panoramas) {
    o.skybox_faces = reader.get<std::vector<int>>("skybox_faces", o.skybox_faces);
    o.max_side = reader.get<int>("image_max_side", o.max_side);
  }
  o.jpeg_quality = reader.get<int>("jpeg_quality", o.jpeg_quality);
  try {
    o.layout = model::parse_image_layout(layout);
    model::PanoramaImages check(o);
  } catch (const Error& e) {
    throw Error(reader.path() + ": " + e.what());
  }
  return o;
}

model::PanoramaImages read_images(model::OptionReader& reader) { return model::PanoramaImages(read_image_options(reader, true)); }

}  // namespace

ModelBackend<LandmarkExtractor> make_llm_landmark_extractor(const YAML::Node& options, const std::string& path,
                                                            const std::filesystem::path& cache_dir,
                                                            std::shared_ptr<const LandmarkExtractor> fallback) {
  model::OptionReader reader(options, path, "llm");
  auto endpoint = read_endpoint(reader, "llm-landmarks", "landmarks", cache_dir);
  reader.reject_unknown();
  return {std::make_unique<LlmLandmarkExtractor>(endpoint, std::move(fallback)), endpoint->shared_counters()};
}

ModelBackend<Grounder> make_vlm_grounder(const YAML::Node& options, const std::string& path,
                                         const std::filesystem::path& cache_dir) {
  model::OptionReader reader(options, path, "vlm");
  auto endpoint = read_endpoint(reader, "vlm-grounding", "grounding", cache_dir);
  auto images = read_images(reader);
  reader.reject_unknown();
  return {std::make_unique<VlmGrounder>(endpoint, std::move(images)), endpoint->shared_counters()};
}

ModelBackend<PathRater> make_vlm_path_rater(const YAML::Node& options, const std::string& path,
                                            const std::filesystem::path& cache_dir) {
  model::OptionReader reader(options, path, "vlm");
  auto endpoint = read_endpoint(reader, "vlm-path-rating", "rating", cache_dir);
  auto images = read_images(reader);
  reader.reject_unknown();
  return {std::make_unique<VlmPathRater>(endpoint, std::move(images)), endpoint->shared_counters()};
}

ModelBackend<Retriever> make_embedding_retriever(const YAML::Node& options, const std::string& path,
                                                 const std::filesystem::path& cache_dir) {
  model::OptionReader reader(options, path, "embedding");
  EmbeddingRetrieverOptions o;
  o.node_embeddings = model::expand_home(reader.require<std::string>("node_embeddings"));
  o.text_embeddings = model::expand_home(reader.get<std::string>("text_embeddings", ""));
  o.text_template = reader.get<std::string>("text_template", o.text_template);
  std::shared_ptr<const model::ModelEndpoint> endpoint;
  std::shared_ptr<const model::CallCounters> counters = std::make_shared<const model::CallCounters>();
  if (reader.has("base_url")) {
    endpoint = read_endpoint(reader, "embedding-retrieval", "retrieval", cache_dir);
    counters = endpoint->shared_counters();
  } else {
    for (const char* key : {"model", "api_key_env", "modality", "cache", "timeout_s", "max_concurrency", "retries"})
      if (reader.has(key)) throw Error(reader.where(key) + " needs base_url (an embeddings server) beside it");
  }
  reader.reject_unknown();
  return {std::make_unique<EmbeddingRetriever>(std::move(o), endpoint), counters};
}

namespace {

CaptionOptions read_caption_options(model::OptionReader& reader) {
  CaptionOptions o;
  o.crops_per_request = reader.get<int>("crops_per_request", o.crops_per_request);
  o.heading_offset_deg = reader.get<double>("heading_offset_deg", o.heading_offset_deg);
  o.view.horizontal_fov_deg = reader.get<double>("crop_fov_deg", o.view.horizontal_fov_deg);
  o.view.width = reader.get<int>("crop_width", o.view.width);
  if (o.view.width < 16 || o.view.width > 4096) throw Error(reader.where("crop_width") + " must be 16-4096 pixels");
  if (o.view.horizontal_fov_deg < 10 || o.view.horizontal_fov_deg > 150)
    throw Error(reader.where("crop_fov_deg") + " must be 10-150 degrees");
  o.view.height = o.view.width * 3 / 4;
  try {
    caption_requests(o.crops_per_request);
  } catch (const Error& e) {
    throw Error(reader.where("crops_per_request") + ": " + e.what());
  }
  return o;
}

}  // namespace

std::unique_ptr<VlmCaptioner> make_vlm_captioner(const YAML::Node& options, const std::string& path,
                                                 const std::filesystem::path& cache_dir) {
  model::OptionReader reader(options, path, "vlm");
  auto endpoint = read_endpoint(reader, "vlm-captioning", "captioning", cache_dir);
  auto images = read_image_options(reader, false);
  const CaptionOptions caption = read_caption_options(reader);
  reader.reject_unknown();
  return std::make_unique<VlmCaptioner>(endpoint, std::move(images), caption);
}

CaptionSettings read_caption_settings(const YAML::Node& options, const std::string& path) {
  model::OptionReader reader(options, path, "vlm");
  CaptionSettings settings{model::read_server_options(reader), read_caption_options(reader)};
  return settings;
}

}  // namespace travel
