// The services pipeline with its model backends pointed at a stand-in OpenAI-compatible
// server (LLM landmarks, VLM grounding over tiny JPEG panoramas): every episode completes,
// and the model usage each stage worker measured and sent back in its replies adds up, per
// episode and in summary.json, to exactly what the in-process run of the same episodes counts
// (the reply cache is off, so both make every call). With the server in fault mode (HTTP 500s,
// then requests held past the client's timeout) the calls are retried and every episode
// finishes as undisturbed; a server that keeps failing past the retry budget turns the
// episodes into explicit error records.
#include <gtest/gtest.h>

#include <atomic>

#include <nlohmann/json.hpp>

#include "tests/support/demo_panoramas.hpp"
#include "tests/support/service_processes.hpp"
#include "tests/support/stand_in_model_server.hpp"

namespace travel::testing {
namespace {

nlohmann::json read_json(const std::filesystem::path& file) { return nlohmann::json::parse(read_text_file(file.string())); }

std::string system_prompt(const nlohmann::json& body) {
  for (const auto& m : body["messages"])
    if (m["role"] == "system") return m["content"].is_string() ? m["content"].get<std::string>() : m["content"].dump();
  return {};
}

// The stand-in answers the landmark prompt with two landmarks, each grounding prompt with one
// yes and one no, and each rating prompt with a rating from its number of images; every reply
// costs 10 prompt and 3 completion tokens.
void answer_like_a_model(StandInModelServer& server, std::atomic<int>& landmark_requests,
                         std::atomic<int>& grounding_requests, std::atomic<int>& rating_requests) {
  server.on_chat([&](const httplib::Request& request, httplib::Response& response) {
    const auto body = nlohmann::json::parse(request.body);
    std::string content;
    if (system_prompt(body).find("list the landmarks") != std::string::npos) {
      ++landmark_requests;
      content = "[\"hallway\", \"kitchen\"]";
    } else if (system_prompt(body).find("look at panoramas") != std::string::npos) {
      ++grounding_requests;
      content = "[\"yes\", \"no\"]";
    } else {
      ++rating_requests;
      int images = 0;
      for (const auto& part : body["messages"].back()["content"]) images += part.value("type", "") == "image_url";
      content = "{\"rating\": " + std::to_string(1 + images % 5) + "}";
    }
    response.set_content(StandInModelServer::chat_reply(content), "application/json");
  });
}

std::filesystem::path write_config(const TempDir& dir, const std::filesystem::path& data_root,
                                   const std::filesystem::path& image_root, const std::string& base_url,
                                   const std::string& ranking, const std::string& retry) {
  const std::string server = "base_url: " + base_url + ", model: stand-in, " + retry + ", cache: none";
  const std::string yaml =
      "data_root: " + data_root.string() +
      "\nsplit: val_seen\nmap: connectivity\n"
      "method: {hypotheses: top_k, top_k: 3, repeats: 3, seed: 0, success_ndtw: 0.87, ranking: " + ranking + "}\n"
      "backends:\n"
      "  landmarks: {kind: llm, " + server + "}\n"
      "  retrieval: {kind: embedded}\n"
      "  grounding: {kind: vlm, " + server + ", image_root: " + image_root.string() +
      ", image_max_side: 32, pricing: {input_per_mtok: 2.5, output_per_mtok: 10}}\n"
      "  rating: {kind: vlm, " + server + ", image_root: " + image_root.string() + ", image_max_side: 32}\n"
      "services:\n  broker: tcp://127.0.0.1:*\n  coordinator: tcp://127.0.0.1:*\n"
      "  workers: {landmarks: 1, retrieval: 1, paths: 1, grounding: 2, alignment: 1, rating: 2}\n"
      "  heartbeat_ms: 200\n  liveness: 5\n  request_timeout_ms: 20000\n  request_retries: 2\n  window: 8\n"
      "  grounding_batch_nodes: 4\n  log_dir: " + dir.file("logs") + "\n";
  return dir.write("model-services.yaml", yaml);
}

// Each test: the demo world with a tiny panorama per viewpoint, and the stand-in server answering
// like a model and counting the requests of each kind.
class ServicesModelBackends : public ::testing::Test {
 protected:
  void SetUp() override {
    TRAVEL_SKIP_WITHOUT_GLOVE();  // the embedded retriever
    world = make_demo_world(dir);
    write_panoramas(world, images());
    answer_like_a_model(server, landmark_requests, grounding_requests, rating_requests);
  }
  std::filesystem::path images() const { return dir.path() / "images"; }
  std::filesystem::path config(const std::string& ranking = "alignment",
                               const std::string& retry = "timeout_s: 10, retries: 1, backoff_initial_ms: 1, backoff_max_ms: 2") {
    return write_config(dir, world, images(), server.base_url(), ranking, retry);
  }
  // `travel run` in MODE (in-process | services), its output under dir/MODE.
  CliResult run(const std::filesystem::path& config_file, const std::string& mode) {
    return run_travel({"run", "--mode", mode, "--config", config_file.string(), "--out", dir.file(mode)},
                      dir.file(mode + ".stderr"));
  }

  TempDir dir;
  std::filesystem::path world;
  StandInModelServer server;
  std::atomic<int> landmark_requests{0}, grounding_requests{0}, rating_requests{0};
};

TEST_F(ServicesModelBackends, UsageThroughTheServicesEqualsInProcess) {
  const auto config = this->config();

  const auto a = run(config, "in-process");
  ASSERT_EQ(a.status, 0) << a.output();
  const int in_process_landmarks = landmark_requests.exchange(0), in_process_grounding = grounding_requests.exchange(0);
  const auto b = run(config, "services");
  ASSERT_EQ(b.status, 0) << b.output();
  EXPECT_NE(b.stdout.find(" episodes (0 errors)"), std::string::npos) << b.stdout;
  // The services asked the server exactly as often as the in-process run did.
  EXPECT_GT(in_process_landmarks, 0);
  EXPECT_GT(in_process_grounding, 0);
  EXPECT_EQ(landmark_requests.load(), in_process_landmarks);
  EXPECT_EQ(grounding_requests.load(), in_process_grounding);
  EXPECT_EQ(rating_requests.load(), 0);

  const auto sa = read_json(dir.path() / "in-process" / "summary.json");
  const auto sb = read_json(dir.path() / "services" / "summary.json");
  EXPECT_EQ(sb.value("errors", -1), 0);
  ASSERT_TRUE(sb.contains("usage")) << sb.dump(2);
  EXPECT_EQ(sa["usage"], sb["usage"]);
  const auto& stages = sb["usage"]["stages"];
  EXPECT_EQ(stages["landmarks"]["calls"], in_process_landmarks);
  EXPECT_EQ(stages["landmarks"]["http_requests"], in_process_landmarks);
  EXPECT_EQ(stages["landmarks"]["prompt_tokens"], 10 * in_process_landmarks);
  EXPECT_EQ(stages["grounding"]["calls"], in_process_grounding);
  EXPECT_EQ(stages["grounding"]["completion_tokens"], 3 * in_process_grounding);
  // Priced where asked: 10 prompt tokens at $2.50 and 3 completion tokens at $10 per million.
  EXPECT_NEAR(stages["grounding"]["cost_usd"].get<double>(), in_process_grounding * 55e-6, 1e-12);
  EXPECT_EQ(stages["landmarks"]["cost_usd"], 0.0);  // not priced
  EXPECT_NEAR(sb["usage"]["cost_usd"].get<double>(), in_process_grounding * 55e-6, 1e-12);
  EXPECT_EQ(sa["per_scan"], sb["per_scan"]);

  // Episode by episode, the same lines, usage included.
  const auto la = read_lines(dir.path() / "in-process" / "episodes.jsonl");
  const auto lb = read_lines(dir.path() / "services" / "episodes.jsonl");
  ASSERT_FALSE(la.empty());
  ASSERT_EQ(la.size(), lb.size());
  for (size_t i = 0; i < la.size(); ++i) {
    const auto ea = nlohmann::json::parse(la[i]), eb = nlohmann::json::parse(lb[i]);
    EXPECT_EQ(ea["usage"], eb["usage"]) << "episode " << ea.value("id", "") << " (line " << i + 1 << ")";
    EXPECT_EQ(la[i], lb[i]) << "episodes.jsonl line " << i + 1;
    EXPECT_GT(eb["usage"]["stages"]["landmarks"]["calls"].get<int>(), 0) << lb[i];
  }
}

// Approach II through the services: the hypotheses go to the rating workers (which travel-launch
// starts only for this ranking) instead of grounding + alignment; results and usage as in-process.
TEST_F(ServicesModelBackends, RatingThroughTheServicesEqualsInProcess) {
  const auto config = this->config("rating");

  const auto a = run(config, "in-process");
  ASSERT_EQ(a.status, 0) << a.output();
  const int in_process_ratings = rating_requests.exchange(0);
  const auto b = run(config, "services");
  ASSERT_EQ(b.status, 0) << b.output();
  EXPECT_NE(b.stdout.find(" episodes (0 errors)"), std::string::npos) << b.stdout;
  EXPECT_GT(in_process_ratings, 0);
  EXPECT_EQ(rating_requests.load(), in_process_ratings);
  EXPECT_EQ(grounding_requests.load(), 0);
  const auto logs = dir.path() / "services" / "logs";
  EXPECT_TRUE(std::filesystem::exists(logs / "rating-0.log"));
  EXPECT_TRUE(std::filesystem::exists(logs / "rating-1.log"));
  EXPECT_FALSE(std::filesystem::exists(logs / "grounding-0.log"));
  EXPECT_FALSE(std::filesystem::exists(logs / "alignment-0.log"));

  const auto sa = read_json(dir.path() / "in-process" / "summary.json");
  const auto sb = read_json(dir.path() / "services" / "summary.json");
  EXPECT_EQ(sb.value("errors", -1), 0);
  EXPECT_EQ(sa["usage"], sb["usage"]);
  EXPECT_EQ(sb["usage"]["stages"]["rating"]["calls"], in_process_ratings);
  EXPECT_EQ(sa["overall"], sb["overall"]);
  const auto la = read_lines(dir.path() / "in-process" / "episodes.jsonl");
  const auto lb = read_lines(dir.path() / "services" / "episodes.jsonl");
  ASSERT_FALSE(la.empty());
  ASSERT_EQ(la.size(), lb.size());
  for (size_t i = 0; i < la.size(); ++i) EXPECT_EQ(la[i], lb[i]) << "episodes.jsonl line " << i + 1;
}

// episodes.jsonl without the model counts, which retries change.
std::vector<std::string> without_usage(const std::vector<std::string>& lines) {
  std::vector<std::string> out;
  for (const auto& line : lines) {
    auto j = nlohmann::json::parse(line);
    j.erase("usage");
    out.push_back(j.dump());
  }
  return out;
}

TEST_F(ServicesModelBackends, ServerThatErrorsThenHangsIsRetriedAndEveryEpisodeFinishesUnchanged) {
  using namespace std::chrono_literals;
  // A retry budget of 21 attempts, each given 1 s, with jittered backoff from 100 ms up to
  // 500 ms between them: enough to outlast the faults below.
  const auto config = this->config("alignment", "timeout_s: 1, retries: 20, backoff_initial_ms: 100, backoff_max_ms: 500");
  const auto a = run(config, "in-process");
  ASSERT_EQ(a.status, 0) << a.output();

  // From the services' first request: 1 s of HTTP 500s, then 1 s of requests held 1.5 s.
  server.faults_from_next_request({{.period = 1000ms, .status = 500}, {.period = 1000ms, .hang = 1500ms}});
  const auto b = run(config, "services");
  ASSERT_EQ(b.status, 0) << b.output() << "\nlandmarks-0.log:\n"
                          << read_text_file(dir.file("services/logs/landmarks-0.log"));
  EXPECT_NE(b.stdout.find("15 episodes (0 errors)"), std::string::npos) << b.stdout;
  EXPECT_GT(server.faulted(), 0);
  const auto sb = read_json(dir.path() / "services" / "summary.json");
  EXPECT_GT(sb["usage"]["retries"].get<int>(), 0) << sb["usage"].dump(2);
  EXPECT_EQ(sb["usage"]["failures"].get<int>(), 0) << sb["usage"].dump(2);
  const auto la = without_usage(read_lines(dir.path() / "in-process" / "episodes.jsonl"));
  const auto lb = without_usage(read_lines(dir.path() / "services" / "episodes.jsonl"));
  ASSERT_EQ(la.size(), 15u);
  ASSERT_EQ(la.size(), lb.size());
  for (size_t i = 0; i < la.size(); ++i) EXPECT_EQ(la[i], lb[i]) << "episodes.jsonl line " << i + 1;
}

TEST_F(ServicesModelBackends, ServerThatKeepsFailingPastTheRetryBudgetLeavesExplicitErrorRecords) {
  server.fail_for(std::chrono::minutes(10), 503);
  const auto config = this->config();
  const auto b = run(config, "services");
  EXPECT_EQ(b.status, 1) << b.output();
  EXPECT_NE(b.stdout.find("15 episodes (15 errors)"), std::string::npos) << b.stdout;
  const auto lines = read_lines(dir.path() / "services" / "episodes.jsonl");
  ASSERT_EQ(lines.size(), 15u);
  for (const auto& line : lines) {
    const auto e = nlohmann::json::parse(line);
    ASSERT_TRUE(e["error"].is_string()) << line;
    const std::string error = e["error"];
    EXPECT_NE(error.find("landmarks service failed"), std::string::npos) << error;
    EXPECT_NE(error.find("503"), std::string::npos) << error;
    EXPECT_NE(error.find("after 2 attempts"), std::string::npos) << error;
  }
  // Two attempts per episode's landmark call (retries: 1), nothing asked after it failed.
  EXPECT_EQ(server.faulted(), 30);
  EXPECT_EQ(grounding_requests.load(), 0);
}

// Episodes that fail (a panorama missing) count as the agent that never moved, in both modes
// alike: `overall` is the mean over all 15 lines' repeats, `overall_completed` over the others,
// and the independent check agrees.
TEST_F(ServicesModelBackends, FailedEpisodesCountAsNeverMovedInBothModes) {
  std::filesystem::remove(images() / "demo_house" / "bed_1.jpg");  // the start of some episodes
  const auto config = this->config();
  const auto a = run(config, "in-process");
  const auto b = run(config, "services");
  // The same records but for the error's wording (the services name the stage that failed) and
  // a failed episode's usage (which of its calls were made before the failure stopped it
  // depends on timing).
  const auto without_error = [](const std::vector<std::string>& lines) {
    std::vector<std::string> out;
    for (const auto& line : lines) {
      auto e = nlohmann::json::parse(line);
      if (e["error"].is_string()) e.erase("usage");
      e["error"] = e["error"].is_string();
      out.push_back(e.dump());
    }
    return out;
  };
  const auto la = without_error(read_lines(dir.path() / "in-process" / "episodes.jsonl"));
  const auto lb = without_error(read_lines(dir.path() / "services" / "episodes.jsonl"));
  ASSERT_EQ(la.size(), lb.size());
  for (size_t i = 0; i < la.size(); ++i) EXPECT_EQ(la[i], lb[i]) << "episodes.jsonl line " << i + 1;
  // predictions.json, the R2R results format: the same in both modes, a failed episode at its start.
  const auto predictions = read_json(dir.path() / "in-process" / "predictions.json");
  EXPECT_EQ(predictions, read_json(dir.path() / "services" / "predictions.json"));
  ASSERT_EQ(predictions.size(), 15u);
  for (size_t i = 0; i < predictions.size(); ++i) {
    const auto e = nlohmann::json::parse(read_lines(dir.path() / "in-process" / "episodes.jsonl")[i]);
    EXPECT_EQ(predictions[i]["instr_id"], e["id"]);
    const auto& trajectory = predictions[i]["trajectory"];
    EXPECT_EQ(trajectory[0][0], e["reference"][0]);
    EXPECT_EQ(trajectory[0][1], e["heading"]);
    EXPECT_EQ(trajectory.size(), e["chosen"].is_null() ? 1u : e["chosen"].size());
  }
  for (const std::string mode : {"in-process", "services"}) {
    const auto summary = read_json(dir.path() / mode / "summary.json");
    const int errors = summary["errors"];
    ASSERT_GT(errors, 0) << mode;
    ASSERT_LT(errors, 15) << mode;
    EXPECT_EQ(summary["completed"], 15 - errors);
    double sr = 0, sr_completed = 0;
    int samples = 0, samples_completed = 0;
    for (const auto& line : read_lines(dir.path() / mode / "episodes.jsonl")) {
      const auto e = nlohmann::json::parse(line);
      ASSERT_TRUE(e["metrics"].is_object()) << line;  // failed ones too: never moved
      if (e["error"].is_string()) {
        EXPECT_TRUE(e["chosen"].is_null());
        EXPECT_DOUBLE_EQ(e["metrics"]["tl"].get<double>(), 0.0) << line;
      }
      for (const auto& m : e["metrics_per_repeat"]) {
        sr += m["sr"].get<bool>();
        ++samples;
        if (e["error"].is_null()) sr_completed += m["sr"].get<bool>(), ++samples_completed;
      }
    }
    EXPECT_EQ(summary["overall"]["episodes"], 15);
    EXPECT_NEAR(summary["overall"]["sr"].get<double>(), sr / samples, 1e-12) << mode;
    EXPECT_NEAR(summary["overall_completed"]["sr"].get<double>(), sr_completed / samples_completed, 1e-12) << mode;
    const auto& out = mode == "services" ? b : a;
    EXPECT_NE(out.output().find(std::to_string(errors) + " of 15 episodes failed"), std::string::npos) << out.output();
    const std::string check = "python3 '" + std::string(TRAVEL_SOURCE_DIR) + "/tools/verify_metrics/verify_metrics.py' '" +
                              (dir.path() / mode).string() + "' '" + world.string() + "' > '" + dir.file(mode + ".verify") +
                              "' 2>&1";
    EXPECT_EQ(std::system(check.c_str()), 0) << read_text_file(dir.file(mode + ".verify"));
  }
}

}  // namespace
}  // namespace travel::testing
