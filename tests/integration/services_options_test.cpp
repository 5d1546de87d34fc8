// One method per run: a grounding worker started with other options than the run's refuses its
// requests naming itself and the key; one whose config spells the same options otherwise
// answers, with results identical to the in-process run. Never a mix.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>

#include "tests/support/service_processes.hpp"

namespace travel::testing {
namespace {

using namespace std::chrono_literals;

class ServicesOptions : public ::testing::Test {
 protected:
  void SetUp() override {
    TRAVEL_SKIP_WITHOUT_GLOVE();
    world_ = make_demo_world(dir_);
  }

  // The run's config (grounding left to a worker started by hand) and a worker with `grounding`.
  CliResult run_with_grounding_worker(const std::string& grounding) {
    const ServicesSetup run{.data_root = world_, .workers = "{grounding: 0}"};
    auto services = launch_services(dir_, write_services_config(dir_, run));
    EXPECT_FALSE(services.broker.empty()) << read_text_file(services.launcher_log);
    TempDir worker_dir;
    ServicesSetup worker = run;
    worker.grounding_backend = grounding;
    auto by_hand = ChildProcess::spawn(bin_path("travel-grounding"),
                                       {"--config", write_services_config(worker_dir, worker).string(), "--broker",
                                        services.broker},
                                       {dir_.file("grounding.log")});
    EXPECT_EQ(by_hand.read_line(30s).value_or(""), "started grounding") << read_text_file(dir_.file("grounding.log"));
    const auto result =
        run_travel({"submit", "--coordinator", services.coordinator, "--data", world_.string(), "--split", "val_seen",
                    "--out", dir_.file("services"), "--timeout-s", "60"},
                   dir_.file("submit.stderr"));
    by_hand.signal(SIGTERM);
    EXPECT_EQ(by_hand.wait(10s), 0);
    EXPECT_EQ(services.stop(), 0);
    return result;
  }
  std::vector<nlohmann::json> records(const std::string& run) const {
    std::vector<nlohmann::json> out;
    for (const auto& line : read_lines(dir_.path() / run / "episodes.jsonl")) out.push_back(nlohmann::json::parse(line));
    return out;
  }

  TempDir dir_;
  std::filesystem::path world_;
};

TEST_F(ServicesOptions, AGroundingWorkerWithAnotherThresholdRefusesNamingItselfAndTheKey) {
  const auto result = run_with_grounding_worker("{kind: embedded, threshold: 0.5}");
  EXPECT_EQ(result.status, 1) << result.output();
  EXPECT_NE(result.stdout.find("15 episodes (15 errors)"), std::string::npos) << result.output();
  const auto episodes = records("services");
  ASSERT_EQ(episodes.size(), 15u);
  for (const auto& e : episodes) {
    const std::string error = e.value("error", "");
    EXPECT_NE(error.find("grounding service failed: STATUS_CODE_FAILED_PRECONDITION"), std::string::npos) << error;
    EXPECT_NE(error.find("travel-grounding on "), std::string::npos) << error;
    EXPECT_NE(error.find("backends.grounding.threshold is 0.5 here, 0.6 in the run"), std::string::npos) << error;
  }
  const auto summary = nlohmann::json::parse(read_text_file(dir_.file("services/summary.json")));
  EXPECT_EQ(summary["options"]["backends.grounding.threshold"], "0.6");
  EXPECT_EQ(summary["options_digest"].get<std::string>().size(), 32u);
}

TEST_F(ServicesOptions, AWorkerSpellingTheSameOptionsOtherwiseGivesTheInProcessResults) {
  // threshold 0.60 is 0.6; graded and graded_floor are the built-in defaults written out.
  const auto result = run_with_grounding_worker("{kind: embedded, threshold: 0.60, graded: yes, graded_floor: 0.6}");
  ASSERT_EQ(result.status, 0) << result.output();
  const auto in_process = run_travel({"run", "--config", dir_.file("services.yaml"), "--out", dir_.file("in-process")},
                                     dir_.file("in-process.stderr"));
  ASSERT_EQ(in_process.status, 0) << in_process.output();
  EXPECT_EQ(read_lines(dir_.path() / "in-process" / "episodes.jsonl"), read_lines(dir_.path() / "services" / "episodes.jsonl"));
  const auto a = nlohmann::json::parse(read_text_file(dir_.file("in-process/summary.json")));
  const auto b = nlohmann::json::parse(read_text_file(dir_.file("services/summary.json")));
  EXPECT_EQ(a["options"], b["options"]);
  EXPECT_EQ(a["options_digest"], b["options_digest"]);
}

}  // namespace
}  // namespace travel::testing
