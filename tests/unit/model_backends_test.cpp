// The model-server backends end to end against a real local HTTP server: LLM landmarks
// (strict parsing, one retry, the embedded fallback), VLM grounding over panorama images
// (a missing image becomes the episode's error record), embedding retrieval, VLM path
// rating (Approach II), and the reply cache (a second run sends nothing).
#include <gtest/gtest.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-enum-enum-conversion"
#include <opencv2/imgcodecs.hpp>
#pragma GCC diagnostic pop

#include <fstream>

#include "common/config/config.hpp"
#include "common/model_client/base64.hpp"
#include "common/model_client/model_errors.hpp"
#include "common/model_client/option_reader.hpp"
#include "common/model_client/panorama_images.hpp"
#include "common/eval/result_json.hpp"
#include "common/eval/summary.hpp"
#include "common/pipeline/in_process_pipeline.hpp"
#include "common/pipeline/run_episodes.hpp"
#include "common/backends/backend_factory.hpp"
#include "common/backends/llm_landmark_extractor.hpp"
#include "common/backends/vlm_grounder.hpp"
#include "common/backends/vlm_path_rater.hpp"
#include "common/text/landmark_extractor.hpp"
#include "tests/support/line_world.hpp"
#include "tests/support/stand_in_model_server.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

using testing::StandInModelServer;

void write_npy(const std::filesystem::path& file, const std::vector<std::vector<float>>& rows) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(rows.size()) + ", " +
                       std::to_string(rows.at(0).size()) + "), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(file, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const uint16_t size = static_cast<uint16_t>(header.size());
  out.put(static_cast<char>(size & 0xff)).put(static_cast<char>(size >> 8));
  out << header;
  for (const auto& row : rows) out.write(reinterpret_cast<const char*>(row.data()), row.size() * sizeof(float));
}

void write_lines(const std::filesystem::path& file, const std::vector<std::string>& lines) {
  std::ofstream out(file);
  for (const auto& line : lines) out << line << "\n";
}

// A message's text: its content when that is a plain string, else its text parts together.
std::string text_of(const nlohmann::json& content) {
  if (content.is_string()) return content;
  std::string text;
  for (const auto& part : content)
    if (part["type"] == "text") text += part["text"].get<std::string>();
  return text;
}

std::string system_prompt(const nlohmann::json& body) { return text_of(body["messages"][0]["content"]); }

int count_parts(const nlohmann::json& body, const std::string& type, const std::string& text_prefix = "") {
  int n = 0;
  for (const auto& message : body["messages"])
    for (const auto& part : message["content"].is_array() ? message["content"] : nlohmann::json::array())
      if (part["type"] == type && (text_prefix.empty() || part["text"].get<std::string>().rfind(text_prefix, 0) == 0)) ++n;
  return n;
}

// A scan "tiny" of four viewpoints in a line, a - b - c - d, with panoramas for a, b and c
// (d has none), node embeddings and a text-embedding table:
//   kitchen  -> c best (then d, b);  bathroom -> d best;  bedroom -> b best, then c.
// The stand-in server answers the landmark prompt with ["hallway", <the room named>], every
// grounding prompt with "yes" for each landmark, and rates a walk by its number of places.
class ModelBackends : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::vector<std::string> ids{"a", "b", "c", "d"};
    dir_.write("data/mp3d/connectivity/tiny_connectivity.json", testing::line_connectivity_json(ids));
    std::filesystem::create_directories(dir_.path() / "images" / "tiny");
    for (int i = 0; i < 3; ++i)
      cv::imwrite((dir_.path() / "images" / "tiny" / (ids[i] + ".jpg")).string(),
                  cv::Mat(200, 400, CV_8UC3, cv::Scalar(60 * i, 100, 200 - 60 * i)));
    std::filesystem::create_directories(dir_.path() / "embeddings");
    write_npy(dir_.path() / "embeddings" / "tiny.npy", {{1, 0, 0}, {0, 1, 0}, {0, 0.6f, 0.8f}, {0, 0, 1}});
    write_lines(dir_.path() / "embeddings" / "tiny.ids.txt", ids);
    write_npy(dir_.path() / "texts.npy", {{0, 0.6f, 0.8f}, {0, 0, 1}, {0, 1, 0}});
    write_lines(dir_.path() / "texts.ids.txt", {"kitchen", "bathroom", "bedroom"});

    server_.on_chat([this](const httplib::Request& request, httplib::Response& response) {
      const auto body = nlohmann::json::parse(request.body);
      const std::string system = system_prompt(body);
      std::string content;
      if (system.find("list the landmarks") != std::string::npos) {
        ++landmark_requests_;
        const std::string text = text_of(body["messages"][1]["content"]);
        const std::string prompt = text.substr(text.find("Instruction: "));
        std::string room = "kitchen";
        for (const char* r : {"bathroom", "bedroom"})
          if (prompt.find(r) != std::string::npos) room = r;
        content = landmark_reply_ ? landmark_reply_(prompt) : "[\"hallway\", \"" + room + "\"]";
      } else if (system.find("look at panoramas") != std::string::npos) {
        ++grounding_requests_;
        content = "[\"yes\", \"no\"]";
      } else {
        ++rating_requests_;
        content = "{\"rating\": " + std::to_string(count_parts(body, "text", "Place ")) + "}";
      }
      response.set_content(StandInModelServer::chat_reply(content), "application/json");
    });
  }

  std::string config_yaml(int top_k = 1, const std::string& ranking = "alignment") const {
    const std::string server = "base_url: " + server_.base_url() + ", model: stand-in, timeout_s: 2, retries: 1, "
                               "backoff_initial_ms: 1, backoff_max_ms: 2, cache: " + (dir_.path() / "cache.sqlite").string();
    const std::string images = "image_root: " + (dir_.path() / "images").string() + ", image_max_side: 100";
    return "data_root: " + (dir_.path() / "data").string() + "\n" +
           "method: {hypotheses: top_k, top_k: " + std::to_string(top_k) + ", ranking: " + ranking + "}\n"
           "backends:\n"
           "  landmarks: {kind: llm, " + server + "}\n"
           "  retrieval: {kind: embedding, node_embeddings: " + (dir_.path() / "embeddings").string() +
           ", text_embeddings: " + (dir_.path() / "texts.npy").string() + "}\n"
           "  grounding: {kind: vlm, " + server + ", " + images + "}\n"
           "  rating: {kind: vlm, " + server + ", " + images + "}\n";
  }

  Episode episode(const std::string& instruction) const {
    Episode e;
    e.id = "1_0";
    e.scan = "tiny";
    e.instruction = instruction;
    e.reference = {"a", "b", "c"};
    return e;
  }

  EpisodeResult run(const Config& config, const BackendSet& backends, const Episode& e) const {
    World world(DataRoot(config.data_root), MapKind::kConnectivity);
    return InProcessPipeline(world, backends.view(), config.method).run(e);
  }

  testing::TempDir dir_;
  StandInModelServer server_;
  std::function<std::string(const std::string&)> landmark_reply_;
  std::atomic<int> landmark_requests_{0}, grounding_requests_{0}, rating_requests_{0};
};

TEST_F(ModelBackends, ApproachOneEndToEndThenTheCacheAnswersEverything) {
  const Config config = parse_config(config_yaml(), "test.yaml");
  {
    const BackendSet backends = make_backends(config);
    const EpisodeResult result = run(config, backends, episode("Walk down the hallway into the kitchen."));
    ASSERT_TRUE(result.ok()) << result.error;
    EXPECT_EQ(result.landmarks, (std::vector<std::string>{"hallway", "kitchen"}));
    ASSERT_EQ(result.goals.size(), 1u);
    EXPECT_EQ(result.goals[0].id, "c");
    ASSERT_EQ(result.hypotheses.size(), 1u);
    EXPECT_EQ(result.hypotheses[0].path, (Path{"a", "b", "c"}));
    EXPECT_EQ(result.grounding[0], (GroundingMatrix{{1, 1, 1}, {0, 0, 0}}));
    EXPECT_EQ(grounding_requests_, 3);  // one per node
    const auto calls = backends.model_calls_json();
    EXPECT_EQ(calls["grounding"]["calls"], 3);
    EXPECT_EQ(calls["grounding"]["cache_misses"], 3);
    EXPECT_EQ(calls["landmarks"]["prompt_tokens"], 10);
  }
  const int before = server_.requests();
  const BackendSet again = make_backends(config);
  const EpisodeResult second = run(config, again, episode("Walk down the hallway into the kitchen."));
  ASSERT_TRUE(second.ok()) << second.error;
  EXPECT_EQ(second.grounding, (std::vector<GroundingMatrix>{{{1, 1, 1}, {0, 0, 0}}}));
  EXPECT_EQ(server_.requests(), before);  // zero requests reach the server
  const auto calls = again.model_calls_json();
  EXPECT_EQ(calls["grounding"]["cache_hits"], 3);
  EXPECT_EQ(calls["grounding"]["calls"], 0);
  EXPECT_EQ(calls["landmarks"]["cache_hits"], 1);
}

TEST_F(ModelBackends, EachEpisodeRecordsWhatItsModelCallsCostThenTheCacheMakesThemFree) {
  const Config config = parse_config(config_yaml(), "test.yaml");
  std::vector<Episode> episodes{episode("Walk down the hallway into the kitchen."),   // a-b-c
                                episode("Walk down the hallway into the bedroom.")};  // a-b
  episodes[1].id = "2_0";
  const auto run_all = [&](const BackendSet& backends) {
    World world(DataRoot(config.data_root), MapKind::kConnectivity);
    return run_episodes(InProcessPipeline(world, backends.view(), config.method), episodes, 2);
  };
  {
    const BackendSet backends = make_backends(config);
    const auto results = run_all(backends);  // two episodes at once: neither sees the other's calls
    for (const auto& r : results) ASSERT_TRUE(r.ok()) << r.error;
    const auto kitchen = result_to_json(results[0])["usage"], bedroom = result_to_json(results[1])["usage"];
    EXPECT_EQ(kitchen["stages"]["landmarks"]["calls"], 1);
    EXPECT_EQ(kitchen["stages"]["landmarks"]["prompt_tokens"], 10);
    EXPECT_EQ(kitchen["stages"]["grounding"]["calls"], 3);
    EXPECT_EQ(kitchen["stages"]["grounding"]["completion_tokens"], 9);
    EXPECT_EQ(bedroom["stages"]["grounding"]["calls"], 2);
    EXPECT_FALSE(kitchen["stages"].contains("retrieval"));  // precomputed text embeddings: no server
    EXPECT_EQ(kitchen["calls"], 4);
    EXPECT_EQ(kitchen["http_requests"], 4);
    EXPECT_EQ(kitchen["grounding_cells_naive"], 6);
    EXPECT_EQ(kitchen["grounding_calls"], 3);
    EXPECT_EQ(bedroom["grounding_calls"], 2);
    EXPECT_EQ(kitchen["landmark_fallback"], false);
    const auto summary = summary_to_json(summarize(results, config.method.repeats, config.method.success_ndtw));
    EXPECT_EQ(summary["usage"]["calls"], 7);
    EXPECT_EQ(summary["usage"]["http_requests"], server_.requests());
    EXPECT_EQ(summary["overall"]["grounding_cells_naive"], 10);
    EXPECT_EQ(summary["overall"]["grounding_calls"], 5);
    EXPECT_EQ(summary["usage"]["stages"]["grounding"]["cache_misses"], 5);
    EXPECT_EQ(backends.model_calls_json()["grounding"]["calls"], 5);  // the run-wide counters agree
  }
  const int before = server_.requests();
  const BackendSet again = make_backends(config);
  const auto results = run_all(again);
  EXPECT_EQ(server_.requests(), before);
  for (const auto& r : results) {
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(r.usage.total().calls, 0);
    EXPECT_EQ(r.grounding_calls(), 0);  // cache hits are not calls
    EXPECT_EQ(r.usage.stage("landmarks").cache_hits, 1);
  }
  EXPECT_EQ(results[0].usage.stage("grounding").cache_hits, 3);
  EXPECT_EQ(results[0].grounding_cells_naive(), 6);
}

TEST_F(ModelBackends, TheLandmarkFallbackIsRecordedInTheEpisode) {
  landmark_reply_ = [](const std::string& prompt) {
    return prompt.find("couch") != std::string::npos ? std::string("no JSON here") : "[\"hallway\", \"kitchen\"]";
  };
  const Config config = parse_config(config_yaml(), "test.yaml");
  const BackendSet backends = make_backends(config);
  std::vector<Episode> episodes{episode("Walk past the couch into the kitchen."),
                                episode("Walk down the hallway into the kitchen.")};
  episodes[1].id = "2_0";
  World world(DataRoot(config.data_root), MapKind::kConnectivity);
  const auto results = run_episodes(InProcessPipeline(world, backends.view(), config.method), episodes, 2);
  EXPECT_TRUE(results[0].usage.landmark_fallback());
  EXPECT_EQ(result_to_json(results[0])["usage"]["landmark_fallback"], true);
  EXPECT_EQ(results[0].usage.stage("landmarks").malformed_replies, 2);
  EXPECT_FALSE(results[1].usage.landmark_fallback());
  const auto summary = summary_to_json(summarize(results, config.method.repeats, config.method.success_ndtw));
  EXPECT_EQ(summary["usage"]["landmark_fallbacks"], 1);
  EXPECT_EQ(summary["usage"]["stages"]["landmarks"]["fallbacks"], 1);
}

TEST_F(ModelBackends, FileOptionsStartingWithATildeAreUnderHome) {
  const char* old = std::getenv("HOME");
  const std::string saved = old ? old : "";
  ::setenv("HOME", dir_.path().c_str(), 1);
  std::string yaml = config_yaml();
  for (const std::string name : {"images", "embeddings", "texts.npy", "cache.sqlite"})
    for (size_t at; (at = yaml.find((dir_.path() / name).string())) != std::string::npos;)
      yaml.replace(at, (dir_.path() / name).string().size(), "~/" + (name == "cache.sqlite" ? "home-cache.sqlite" : name));
  ASSERT_NE(yaml.find("image_root: ~/images"), std::string::npos) << yaml;
  const Config config = parse_config(yaml, "test.yaml");
  EpisodeResult result;
  {
    const BackendSet backends = make_backends(config);
    result = run(config, backends, episode("Walk down the hallway into the kitchen."));
  }
  if (old) ::setenv("HOME", saved.c_str(), 1); else ::unsetenv("HOME");
  ASSERT_TRUE(result.ok()) << result.error;
  EXPECT_EQ(result.goals.at(0).id, "c");
  EXPECT_TRUE(std::filesystem::exists(dir_.path() / "home-cache.sqlite"));
  EXPECT_EQ(model::expand_home("~"), std::filesystem::path(saved));
  EXPECT_EQ(model::expand_home("~user/x"), std::filesystem::path("~user/x"));  // only one's own home
}

TEST_F(ModelBackends, AMissingPanoramaBecomesTheEpisodesErrorNamingTheFile) {
  const Config config = parse_config(config_yaml(), "test.yaml");
  const BackendSet backends = make_backends(config);
  const EpisodeResult result = run(config, backends, episode("Go through the hallway to the bathroom."));
  EXPECT_FALSE(result.ok());
  EXPECT_NE(result.error.find((dir_.path() / "images" / "tiny" / "d.jpg").string()), std::string::npos) << result.error;
  EXPECT_NE(result.error.find("does not exist"), std::string::npos) << result.error;
}

TEST_F(ModelBackends, ApproachTwoRatesEachPathAndTheBestRatedWins) {
  const Config config = parse_config(config_yaml(2, "rating"), "test.yaml");
  const BackendSet backends = make_backends(config);
  ASSERT_NE(backends.rater, nullptr);
  const EpisodeResult result = run(config, backends, episode("Leave the hallway for the bedroom."));
  ASSERT_TRUE(result.ok()) << result.error;
  ASSERT_EQ(result.hypotheses.size(), 2u);  // to b, then to c
  EXPECT_EQ(result.hypotheses[0].path, (Path{"a", "b"}));
  EXPECT_EQ(result.scores, (std::vector<double>{2, 3}));  // the stand-in rates a walk by its length
  EXPECT_EQ(result.chosen, (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(rating_requests_, 2);
  EXPECT_EQ(grounding_requests_, 0);
  const auto rated = server_.bodies().back();
  EXPECT_EQ(count_parts(rated, "image_url"), 3);  // the walk a, b, c
  EXPECT_NE(rated.dump().find("Leave the hallway for the bedroom."), std::string::npos);
}

TEST_F(ModelBackends, RatingRankingWithoutARaterIsAConfigError) {
  try {
    make_backends(parse_config("method: {ranking: rating}\nbackends: {landmarks: {kind: embedded}}", "r.yaml"),
                  {.landmarks = false, .retrieval = false, .grounding = false});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("backends.rating.kind"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_config("method: {ranking: best}", "r.yaml"), Error);
}

TEST_F(ModelBackends, LandmarksMalformedOnceAreAskedAgain) {
  std::atomic<int> asked{0};
  landmark_reply_ = [&](const std::string&) {
    return asked++ == 0 ? std::string("Sure! The landmarks are: hallway, kitchen.") : "[\"hallway\", \"kitchen\"]";
  };
  const Config config = parse_config(config_yaml(), "test.yaml");
  const BackendSet backends = make_backends(config, {.landmarks = true, .retrieval = false, .grounding = false});
  EXPECT_EQ(backends.landmarks->extract("Walk to the kitchen."), (std::vector<std::string>{"hallway", "kitchen"}));
  EXPECT_EQ(landmark_requests_, 2);
  const auto retry = server_.bodies().back();
  EXPECT_EQ(retry["messages"].size(), 4u);  // the bad answer and the correction are shown
  EXPECT_EQ(retry["messages"][2]["role"], "assistant");
  const auto calls = backends.model_calls_json()["landmarks"];
  EXPECT_EQ(calls["malformed_replies"], 1);
  EXPECT_EQ(calls["fallbacks"], 0);

  // Both questions are cached under the first one: a second run asks nothing.
  const BackendSet again = make_backends(config, {.landmarks = true, .retrieval = false, .grounding = false});
  EXPECT_EQ(again.landmarks->extract("Walk to the kitchen."), (std::vector<std::string>{"hallway", "kitchen"}));
  EXPECT_EQ(landmark_requests_, 2);
}

TEST_F(ModelBackends, LandmarksMalformedTwiceFallBackToTheEmbeddedExtractor) {
  landmark_reply_ = [](const std::string&) { return std::string("[\"hallway\", 3]"); };
  const Config config = parse_config(config_yaml(), "test.yaml");
  const BackendSet backends = make_backends(config, {.landmarks = true, .retrieval = false, .grounding = false});
  const std::string instruction = "Walk past the couch. Stop just inside the bedroom doorway.";
  EXPECT_EQ(backends.landmarks->extract(instruction), EmbeddedLandmarkExtractor().extract(instruction));
  EXPECT_EQ(landmark_requests_, 2);
  const auto calls = backends.model_calls_json()["landmarks"];
  EXPECT_EQ(calls["malformed_replies"], 2);
  EXPECT_EQ(calls["fallbacks"], 1);
}

TEST_F(ModelBackends, ABodyThatIsNotJsonCountsAsMalformedForLandmarks) {
  server_.on_chat([](const httplib::Request&, httplib::Response& r) { r.set_content("<html>proxy error</html>", "text/html"); });
  const Config config = parse_config(config_yaml(), "test.yaml");
  const BackendSet backends = make_backends(config, {.landmarks = true, .retrieval = false, .grounding = false});
  EXPECT_FALSE(backends.landmarks->extract("Walk into the kitchen.").empty());
  EXPECT_EQ(backends.model_calls_json()["landmarks"]["malformed_replies"], 2);  // asked twice, garbled twice
  EXPECT_EQ(backends.model_calls_json()["landmarks"]["fallbacks"], 1);
}

TEST_F(ModelBackends, GroundingRepliesAreParsedStrictly) {
  EXPECT_EQ(VlmGrounder::parse_reply("[\"Yes\", \"no\", true]", 3), (std::vector<double>{1, 0, 1}));
  EXPECT_EQ(VlmGrounder::parse_reply("```json\n[\"no\"]\n```", 1), (std::vector<double>{0}));
  EXPECT_FALSE(VlmGrounder::parse_reply("[\"yes\"]", 2));
  EXPECT_FALSE(VlmGrounder::parse_reply("[\"maybe\", \"no\"]", 2));
  EXPECT_FALSE(VlmGrounder::parse_reply("yes, no", 2));
  EXPECT_EQ(VlmPathRater::parse_reply("{\"rating\": 4}"), 4.0);
  EXPECT_EQ(VlmPathRater::parse_reply(" 2 "), 2.0);
  EXPECT_FALSE(VlmPathRater::parse_reply("{\"rating\": 6}"));
  EXPECT_FALSE(VlmPathRater::parse_reply("{\"rating\": 3.5}"));
  EXPECT_FALSE(VlmPathRater::parse_reply("I'd say 4"));
  EXPECT_EQ(LlmLandmarkExtractor::parse_reply(" [\" hallway \", \"kitchen bar\"] "),
            (std::vector<std::string>{"hallway", "kitchen bar"}));
  EXPECT_FALSE(LlmLandmarkExtractor::parse_reply("[]"));
  EXPECT_FALSE(LlmLandmarkExtractor::parse_reply("[\"\"]"));
}

TEST_F(ModelBackends, GroundingMalformedTwiceFailsNamingTheNode) {
  server_.on_chat([](const httplib::Request&, httplib::Response& r) {
    r.set_content(StandInModelServer::chat_reply("I see a kitchen."), "application/json");
  });
  const Config config = parse_config(config_yaml(), "test.yaml");
  const BackendSet backends = make_backends(config, {.landmarks = false, .retrieval = false, .grounding = true});
  World world(DataRoot(config.data_root), MapKind::kConnectivity);
  try {
    backends.grounder->ground(*world.scene("tiny"), {"kitchen"}, {"b"});
    FAIL();
  } catch (const model::MalformedReply& e) {
    EXPECT_NE(std::string(e.what()).find("viewpoint b in scan tiny"), std::string::npos) << e.what();
  }
  EXPECT_EQ(server_.requests(), 2);
}

TEST_F(ModelBackends, PanoramasAreShrunkAndSkyboxFacesFollowTheMatterportLayout) {
  model::PanoramaImageOptions options;
  options.image_root = dir_.path() / "images";
  options.max_side = 100;
  const model::PanoramaImages equirectangular(options);
  const auto jpegs = equirectangular.jpegs("tiny", "a");
  ASSERT_EQ(jpegs.size(), 1u);
  const cv::Mat decoded = cv::imdecode(std::vector<uchar>(jpegs[0].begin(), jpegs[0].end()), cv::IMREAD_COLOR);
  EXPECT_EQ(decoded.cols, 100);
  EXPECT_EQ(decoded.rows, 50);

  options.layout = model::ImageLayout::kSkybox;
  const model::PanoramaImages skybox(options);
  const auto files = skybox.files("tiny", "a");
  ASSERT_EQ(files.size(), 6u);
  EXPECT_EQ(files[2], dir_.path() / "images" / "tiny" / "matterport_skybox_images" / "a_skybox2_sami.jpg");
  for (int face = 0; face < 6; ++face)
    cv::imwrite(skybox.files("tiny", "b")[face].string(), (std::filesystem::create_directories(files[0].parent_path()),
                                                           cv::Mat(64, 64, CV_8UC3, cv::Scalar(face * 40, 0, 0))));
  EXPECT_EQ(skybox.jpegs("tiny", "b").size(), 6u);
  try {
    skybox.jpegs("tiny", "a");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a_skybox0_sami.jpg"), std::string::npos) << e.what();
  }
}

TEST_F(ModelBackends, EmbeddingRetrievalRanksByCosineAndCanAskAServer) {
  server_.on_embeddings([](const httplib::Request& request, httplib::Response& r) {
    const auto body = nlohmann::json::parse(request.body);
    EXPECT_EQ(body["modality"], "text");
    EXPECT_EQ(body["input"][0], "a photo of a pantry");
    r.set_content(R"({"data":[{"index":0,"embedding":[0.0, 0.0, 2.0]}]})", "application/json");
  });
  const Config config = parse_config(
      "backends:\n  retrieval: {kind: embedding, node_embeddings: " + (dir_.path() / "embeddings").string() +
          ", text_embeddings: " + (dir_.path() / "texts.npy").string() + ", text_template: 'a photo of a {landmark}', " +
          "base_url: " + server_.base_url() + ", model: siglip, modality: text, cache: none}\n",
      "r.yaml");
  const BackendSet backends = make_backends(config, {.landmarks = false, .retrieval = true, .grounding = false});
  World world(DataRoot(dir_.path() / "data"), MapKind::kConnectivity);
  const auto scene = world.scene("tiny");
  // "a photo of a pantry" is not in the table: the server embeds it as [0, 0, 1] -> d, c.
  const auto goals = backends.retriever->retrieve(*scene, {"hallway", "pantry"}, 2);
  ASSERT_EQ(goals.size(), 2u);
  EXPECT_EQ(goals[0].id, "d");
  EXPECT_NEAR(goals[0].score, 1.0, 1e-6);
  EXPECT_EQ(goals[1].id, "c");
  EXPECT_NEAR(goals[1].score, 0.8, 1e-6);
  EXPECT_EQ(server_.requests(), 1);
  EXPECT_TRUE(backends.retriever->retrieve(*scene, {}, 2).empty());
}

TEST_F(ModelBackends, EmbeddingFilesThatDoNotMatchAreNamed) {
  write_lines(dir_.path() / "embeddings" / "tiny.ids.txt", {"a", "b", "c", "e"});
  const Config config = parse_config(config_yaml(), "test.yaml");
  const BackendSet backends = make_backends(config, {.landmarks = false, .retrieval = true, .grounding = false});
  World world(DataRoot(config.data_root), MapKind::kConnectivity);
  try {
    backends.retriever->retrieve(*world.scene("tiny"), {"kitchen"}, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("viewpoint d of scan tiny has no embedding in"), std::string::npos) << e.what();
  }
  write_lines(dir_.path() / "embeddings" / "tiny.ids.txt", {"a", "b"});
  const BackendSet fresh = make_backends(config, {.landmarks = false, .retrieval = true, .grounding = false});
  try {
    fresh.retriever->retrieve(*world.scene("tiny"), {"kitchen"}, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("names 2 rows but"), std::string::npos) << e.what();
  }
}

TEST_F(ModelBackends, UnknownOptionsAndKindsAreNamed) {
  const auto error_of = [](const std::string& yaml) -> std::string {
    try {
      make_backends(parse_config(yaml, "b.yaml"), {.landmarks = false, .retrieval = false, .grounding = true});
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("backends: {grounding: {kind: vlm, base_url: x, model: m, image_root: /i, max_token: 9}}")
                .find("backends.grounding.max_token is not an option of the vlm backend"),
            std::string::npos);
  EXPECT_NE(error_of("backends: {grounding: {kind: vlm, model: m, image_root: /i}}")
                .find("backends.grounding.base_url is required"),
            std::string::npos);
  EXPECT_NE(error_of("backends: {grounding: {kind: gpt}}").find("embedded | vlm"), std::string::npos);
}

TEST(ModelConfigs, ShippedModelServerConfigsParse) {
  for (const char* name : {"configs/vllm.yaml", "configs/ollama.yaml", "configs/llamacpp.yaml", "configs/openai.yaml"}) {
    const Config c = load_config(std::filesystem::path(TRAVEL_SOURCE_DIR) / name);
    EXPECT_EQ(c.landmarks.kind, "llm") << name;
    EXPECT_EQ(c.retrieval.kind, "embedding") << name;
    EXPECT_EQ(c.grounding.kind, "vlm") << name;
    EXPECT_EQ(c.rating.kind, "vlm") << name;
  }
}

TEST(ModelConfigs, ShippedModelServerConfigsBuildTheirBackends) {
  testing::TempDir cache;
  ::setenv("TRAVEL_CACHE_DIR", cache.path().c_str(), 1);
  ::setenv("OPENAI_API_KEY", "sk-not-used", 1);
  for (const char* name : {"configs/vllm.yaml", "configs/ollama.yaml", "configs/llamacpp.yaml", "configs/openai.yaml"}) {
    Config c = load_config(std::filesystem::path(TRAVEL_SOURCE_DIR) / name);
    c.method.ranking = Ranking::kRating;
    const BackendSet set = make_backends(c, {.landmarks = true, .retrieval = false, .grounding = true, .rating = true});
    EXPECT_NE(set.grounder, nullptr) << name;
    EXPECT_NE(set.rater, nullptr) << name;
    if (c.retrieval.options["text_embeddings"]) {
      // Every option is known; only the (absent here) precomputed table stops it.
      const std::string table = std::filesystem::path(c.retrieval.options["text_embeddings"].as<std::string>()).filename();
      try {
        make_backends(c, {.landmarks = false, .retrieval = true, .grounding = false, .rating = false});
        ADD_FAILURE() << name << ": built without its embedding table";
      } catch (const Error& e) {
        const std::string why = e.what();
        EXPECT_NE(why.find(table), std::string::npos) << name << ": " << why;
        EXPECT_EQ(why.find("is not an option"), std::string::npos) << name << ": " << why;
        EXPECT_EQ(why.find("wrong type"), std::string::npos) << name << ": " << why;
      }
    } else {
      EXPECT_NO_THROW(make_backends(c, {.landmarks = false, .retrieval = true, .grounding = false, .rating = false})) << name;
    }
  }
  EXPECT_TRUE(std::filesystem::exists(cache.path() / "model-replies.sqlite"));
  ::unsetenv("OPENAI_API_KEY");
  ::unsetenv("TRAVEL_CACHE_DIR");
}

}  // namespace
}  // namespace travel
