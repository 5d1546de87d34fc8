// The services with their default settings against a model that answers in 100 ms and now and
// then refuses (429 / 503) or answers nonsense: no request expires while it waits for a busy
// worker, no prompt is asked twice, one worker keeps several calls in flight, and the results are
// those of the in-process run against the same model. Then the drills: a grounding worker frozen
// (SIGSTOP) past its heartbeats or killed mid-run, the model server down for a few seconds, and
// gone for good.
#include <gtest/gtest.h>
#include <signal.h>

#include <memory>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/support/service_processes.hpp"  // before httplib (latency_model.hpp), whose macros break Eigen
#include "tests/support/demo_panoramas.hpp"
#include "tests/support/latency_model.hpp"

namespace travel::testing {
namespace {

using namespace std::chrono_literals;

// A lost worker's calls that another worker makes again: those it had sent (max_concurrency, 8)
// plus those answered but not yet in the cache when it went; seen: 5 to 11.
constexpr int kCallsAskedAgainAtMost = 16;

// episodes.jsonl without the model counts, which retries and cache hits change.
std::vector<std::string> results_of(const std::filesystem::path& out) {
  std::vector<std::string> lines;
  for (const auto& line : read_lines(out / "episodes.jsonl")) {
    auto episode = nlohmann::json::parse(line);
    episode.erase("usage");
    lines.push_back(episode.dump());
  }
  return lines;
}

class ServicesAtModelLatency : public ::testing::Test {
 protected:
  void SetUp() override {
    TRAVEL_SKIP_WITHOUT_GLOVE();  // the embedded retriever
    world_ = make_demo_world(dir_);
    write_panoramas(world_, dir_.path() / "images");
    start_server();
  }

  void start_server(int port = 0) {
    server_ = std::make_unique<StandInModelServer>(port);
    server_base_url_ = server_->base_url();
    model_.serve_on(*server_);
  }

  // The paper's procedure with an LLM for the landmarks and a VLM grounding; every services
  // setting but the endpoints and the worker counts is the shipped default. Each config has its
  // own reply cache, so that a run asks the server everything once.
  std::filesystem::path config(const std::string& name, int grounding_workers, const std::string& server_extra = "",
                               const std::string& services_extra = "") {
    const std::string server = "base_url: " + server_->base_url() + ", model: stand-in, max_concurrency: 8, cache: " +
                               dir_.file(name + "-replies.sqlite") + server_extra;
    const std::string yaml =
        "data_root: " + world_.string() + "\nsplit: val_seen\n"
        "method: {hypotheses: top_k, ranking: alignment, top_k: 3, repeats: 3, seed: 0}\n"
        "backends:\n"
        "  landmarks: {kind: llm, " + server + "}\n"
        "  retrieval: {kind: embedded}\n"
        "  grounding: {kind: vlm, " + server + ", image_root: " + dir_.file("images") + ", image_max_side: 32}\n"
        "services:\n  broker: tcp://127.0.0.1:*\n  coordinator: tcp://127.0.0.1:*\n"
        "  workers: {landmarks: 1, retrieval: 1, paths: 1, grounding: " + std::to_string(grounding_workers) +
        ", alignment: 1}\n  log_dir: " + dir_.file(name + "-logs") + "\n" + services_extra;
    return dir_.write(name + ".yaml", yaml);
  }

  std::filesystem::path in_process_baseline() {
    const auto result = run_travel({"run", "--config", config("in-process", 1).string(), "--out", dir_.file("in-process")},
                                   dir_.file("in-process.stderr"));
    EXPECT_EQ(result.status, 0) << result.output();
    model_.reset();
    return dir_.path() / "in-process";
  }

  // travel-launch from `config`, and `travel submit` of the demo episodes to it, running.
  struct Submission {
    LaunchedServices services;
    ChildProcess submit;
  };
  Submission submit_to_services(const std::filesystem::path& config_file) {
    auto services = launch_services(dir_, config_file);
    auto submit = ChildProcess::spawn(bin_path("travel"),
                                      {"submit", "--coordinator", services.coordinator, "--data", world_.string(), "--split",
                                       "val_seen", "--out", dir_.file("services"), "--timeout-s", "60"},
                                      {dir_.file("submit.stderr")});
    return {std::move(services), std::move(submit)};
  }

  void wait_for_answers(std::size_t prompts) {
    for (int i = 0; i < 600 && model_.answers().size() < prompts; ++i) std::this_thread::sleep_for(10ms);
  }

  TempDir dir_;
  std::filesystem::path world_;
  std::string server_base_url_;  // of the last server started, still known once it is gone
  LatencyModel model_{100ms};
  std::unique_ptr<StandInModelServer> server_;
};

TEST_F(ServicesAtModelLatency, DefaultSettingsAndOneWorkerFinishEveryEpisodeAndAskEachPromptOnce) {
  const auto expected = results_of(in_process_baseline());
  const auto run = run_travel({"run", "--mode", "services", "--config", config("services", 1).string(), "--out",
                               dir_.file("services")},
                              dir_.file("services.stderr"));
  ASSERT_EQ(run.status, 0) << run.output() << read_text_file(dir_.file("services/logs/launcher.log"));
  EXPECT_NE(run.stdout.find("15 episodes (0 errors)"), std::string::npos) << run.stdout;
  EXPECT_GT(model_.faults(), 0);  // 429s, 503s and replies that do not parse were met
  EXPECT_EQ(model_.prompts_answered_twice(), 0);
  EXPECT_GE(server_->max_in_flight(), 4) << "the grounding worker did not keep its model busy";
  EXPECT_EQ(results_of(dir_.path() / "services"), expected);
}

TEST_F(ServicesAtModelLatency, AFrozenGroundingWorkersRequestsGoToTheOtherAndNothingIsLost) {
  const auto expected = results_of(in_process_baseline());
  auto [services, submit] = submit_to_services(config("services", 2));
  wait_for_answers(20);
  const auto frozen = services.pid_of("grounding-0");
  ASSERT_TRUE(frozen);
  ::kill(*frozen, SIGSTOP);  // past the broker's 3 s of heartbeats
  std::this_thread::sleep_for(5s);
  ::kill(*frozen, SIGCONT);
  const auto result = finish_travel(submit, dir_.file("submit.stderr"));
  EXPECT_EQ(result.status, 0) << result.output();
  EXPECT_NE(result.stdout.find("15 episodes (0 errors)"), std::string::npos) << result.stdout;
  EXPECT_EQ(results_of(dir_.path() / "services"), expected);
  // Only calls the frozen worker had made and not yet stored (at the server, or answered and
  // waiting for the cache) can be asked again by the other worker: a few of `max_concurrency`.
  const int twice = model_.prompts_answered_twice();
  RecordProperty("prompts_answered_twice", twice);
  EXPECT_LE(twice, kCallsAskedAgainAtMost);
  EXPECT_NE(services.log("broker").find("go to another worker"), std::string::npos) << services.log("broker");
  ASSERT_EQ(services.stop(), 0);
}

TEST_F(ServicesAtModelLatency, AKilledGroundingWorkersRequestsGoToTheOtherAndNothingIsLost) {
  const auto expected = results_of(in_process_baseline());
  auto [services, submit] = submit_to_services(config("services", 2));
  wait_for_answers(20);
  const auto victim = services.pid_of("grounding-0");
  ASSERT_TRUE(victim);
  ::kill(*victim, SIGKILL);
  const auto result = finish_travel(submit, dir_.file("submit.stderr"));
  EXPECT_EQ(result.status, 0) << result.output();
  EXPECT_NE(result.stdout.find("15 episodes (0 errors)"), std::string::npos) << result.stdout;
  EXPECT_EQ(results_of(dir_.path() / "services"), expected);
  EXPECT_LE(model_.prompts_answered_twice(), kCallsAskedAgainAtMost);
  ASSERT_EQ(services.stop(), 0);
}

TEST_F(ServicesAtModelLatency, AModelServerDownForSecondsIsWaitedForAndNothingIsLost) {
  const auto expected = results_of(in_process_baseline());
  auto [services, submit] = submit_to_services(config("services", 1));
  wait_for_answers(20);
  const int port = server_->port();
  server_.reset();  // refused from now on
  std::this_thread::sleep_for(4s);
  start_server(port);
  const auto result = finish_travel(submit, dir_.file("submit.stderr"));
  EXPECT_EQ(result.status, 0) << result.output();
  EXPECT_NE(result.stdout.find("15 episodes (0 errors)"), std::string::npos) << result.stdout;
  EXPECT_EQ(results_of(dir_.path() / "services"), expected);
  ASSERT_EQ(services.stop(), 0);
}

TEST_F(ServicesAtModelLatency, AModelServerGoneForGoodEndsTheEpisodesAsErrorsThatSaySoQuickly) {
  auto [services, submit] = submit_to_services(config("services", 1, ", unreachable_timeout_s: 2"));
  // Gone soon after its first answer: the calls in flight until it is reset (max_concurrency 8)
  // answer a few landmark and grounding requests, far fewer than one episode's grounding needs,
  // so every one of the 15 episodes ends as an error, and each says why.
  wait_for_answers(1);
  ASSERT_GE(model_.answers().size(), 1u) << "the model server was never asked";
  server_.reset();
  const auto gone = std::chrono::steady_clock::now();
  const auto result = finish_travel(submit, dir_.file("submit.stderr"));
  const auto took = std::chrono::steady_clock::now() - gone;
  EXPECT_LT(took, 30s) << "unreachable_timeout_s is 2";
  EXPECT_EQ(result.status, 1) << result.output();
  EXPECT_NE(result.stdout.find("15 episodes (15 errors)"), std::string::npos) << result.stdout;
  const auto lines = read_lines(dir_.path() / "services" / "episodes.jsonl");
  ASSERT_EQ(lines.size(), 15u);
  std::set<std::string> ids;
  for (const auto& line : lines) {
    const auto episode = nlohmann::json::parse(line);
    ids.insert(episode["id"].get<std::string>());
    ASSERT_TRUE(episode["error"].is_string()) << "an episode that ended without the model server: " << line;
    const std::string error = episode["error"];
    EXPECT_NE(error.find("is unreachable"), std::string::npos) << error;
    EXPECT_NE(error.find(server_base_url_), std::string::npos) << "the error does not name the server: " << error;
  }
  EXPECT_EQ(ids.size(), 15u) << "an episode reported twice, or one lost";
  ASSERT_EQ(services.stop(), 0);
}

TEST_F(ServicesAtModelLatency, AnEndToEndDeadlineIsAnExplicitSettingAndAnEpisodeThatHitsItSaysSo) {
  const auto run = run_travel({"run", "--mode", "services", "--config",
                               config("services", 1, "", "  request_deadline_ms: 50\n").string(), "--out",
                               dir_.file("services")},
                              dir_.file("services.stderr"));
  EXPECT_EQ(run.status, 1) << run.output();
  const auto lines = read_lines(dir_.path() / "services" / "episodes.jsonl");
  ASSERT_EQ(lines.size(), 15u);
  for (const auto& line : lines) {
    const auto episode = nlohmann::json::parse(line);
    ASSERT_TRUE(episode["error"].is_string()) << line;  // no model call answers within 50 ms
    EXPECT_NE(episode["error"].get<std::string>().find("DEADLINE_EXCEEDED"), std::string::npos) << line;
    EXPECT_NE(episode["error"].get<std::string>().find("deadline"), std::string::npos) << line;
  }
}

}  // namespace
}  // namespace travel::testing
