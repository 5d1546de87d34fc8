// Faults in the middle of a run, with real processes (travel-launch on 127.0.0.1 ephemeral
// ports, `travel submit` as the client): one process of each kind — every stage's worker, the
// evaluator, the broker, the coordinator — is killed with SIGKILL while episodes are in flight;
// the launcher restarts it, and the run still ends with every episode exactly once and the
// same episodes.jsonl as the undisturbed in-process run of the same config. The coordinator
// resumes from its journal (a torn last line included) and the client reconnects to it.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/support/service_processes.hpp"

namespace travel::testing {
namespace {

using namespace std::chrono_literals;

// The demo world with each of its episodes four times over (new ids): a run long enough to
// be killed in the middle of.
constexpr int kCopies = 4;

class ServicesFaults : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() {
    if (glove_file().empty()) return;
    suite_dir_ = std::make_unique<TempDir>();
    world_ = make_demo_world(*suite_dir_);
    const auto split = world_ / "r2r" / "R2R_val_seen.json";
    const auto episodes = nlohmann::json::parse(read_text_file(split.string()));
    nlohmann::json more = nlohmann::json::array();
    for (int copy = 0; copy < kCopies; ++copy)
      for (auto e : episodes) {
        e["path_id"] = e["path_id"].get<int>() + 100000 * copy;
        more.push_back(e);
      }
    std::ofstream(split) << more.dump();
    const auto config = write_services_config(*suite_dir_, setup());
    const auto baseline =
        run_travel({"run", "--config", config.string(), "--out", suite_dir_->file("baseline")}, suite_dir_->file("baseline.stderr"));
    ASSERT_EQ(baseline.status, 0) << baseline.output();
    // The drills drive the method users run by default.
    const auto summary = nlohmann::json::parse(read_text_file(suite_dir_->file("baseline/summary.json")));
    ASSERT_EQ(summary["hypotheses"], "all_nodes");
    ASSERT_EQ(summary["ranking"], "combined");
    baseline_ = read_lines(suite_dir_->path() / "baseline" / "episodes.jsonl");
  }
  static void TearDownTestSuite() { suite_dir_.reset(); }

  // Quick heartbeats, a small window (so that the run lasts) and retries enough to outlast a
  // restart on a loaded 2-core machine; the built-in default method.
  static ServicesSetup setup() {
    return ServicesSetup{.data_root = world_, .request_timeout_ms = 1500, .request_retries = 8, .window = 3};
  }

  void SetUp() override {
    TRAVEL_SKIP_WITHOUT_GLOVE();
    ASSERT_FALSE(baseline_.empty());
  }

  ChildProcess start_submit(const LaunchedServices& services) {
    return ChildProcess::spawn(bin_path("travel"),
                               {"submit", "--coordinator", services.coordinator, "--data", world_.string(), "--out",
                                dir_.file("out"), "--run-id", "drill", "--timeout-s", "60"},
                               {dir_.file("submit.stderr")});
  }

  // Episodes the coordinator has journaled as finished so far.
  size_t journaled() const {
    const auto lines = read_lines(dir_.path() / "journals" / "drill.coordinator.journal");
    return lines.empty() ? 0 : lines.size() - 1;
  }

  void wait_until_mid_run(ChildProcess& submit) {
    for (int i = 0; i < 600 && journaled() < 6; ++i) std::this_thread::sleep_for(20ms);
    ASSERT_GE(journaled(), 6u) << "the run did not get going";
    ASSERT_TRUE(submit.running()) << "the run was over before the fault";
    ASSERT_LT(journaled(), baseline_.size()) << "the run was over before the fault";
  }

  void expect_complete_and_identical(const CliResult& result) {
    EXPECT_EQ(result.status, 0) << result.output();
    EXPECT_NE(result.stdout.find(std::to_string(baseline_.size()) + " episodes (0 errors)"), std::string::npos)
        << result.output();
    const auto lines = read_lines(dir_.path() / "out" / "episodes.jsonl");
    ASSERT_EQ(lines.size(), baseline_.size());
    std::set<std::string> ids;
    for (size_t i = 0; i < lines.size(); ++i) {
      ids.insert(nlohmann::json::parse(lines[i]).value("id", ""));
      EXPECT_EQ(lines[i], baseline_[i]) << "episodes.jsonl line " << i + 1;
    }
    EXPECT_EQ(ids.size(), baseline_.size()) << "an episode is missing or twice";
    // The run is over: neither journal is left behind.
    EXPECT_FALSE(std::filesystem::exists(dir_.path() / "journals" / "drill.coordinator.journal"));
    EXPECT_FALSE(std::filesystem::exists(dir_.path() / "journals" / "drill.evaluator.journal"));
  }

  TempDir dir_;
  static inline std::unique_ptr<TempDir> suite_dir_;
  static inline std::filesystem::path world_;
  static inline std::vector<std::string> baseline_;
};

// GetParam(): the launcher's name of the process killed.
TEST_P(ServicesFaults, ProcessKilledMidRunIsRestartedAndTheRunCompletesUnchanged) {
  const std::string victim = GetParam();
  auto services = launch_services(dir_, write_services_config(dir_, setup()));
  const auto pid = services.pid_of(victim);
  ASSERT_TRUE(pid) << read_text_file(services.launcher_log);
  auto submit = start_submit(services);
  wait_until_mid_run(submit);
  if (victim == "coordinator") {
    // Stopped, its journal torn as if it died writing a record, then killed.
    ::kill(*pid, SIGSTOP);
    std::ofstream(dir_.path() / "journals" / "drill.coordinator.journal", std::ios::app) << R"({"done":99999,"id":"tor)";
  }
  ::kill(*pid, SIGKILL);
  const auto result = finish_travel(submit, dir_.file("submit.stderr"), 120s);
  expect_complete_and_identical(result);
  if (victim == "coordinator") {
    EXPECT_NE(result.output().find("resumed"), std::string::npos) << result.output();
    EXPECT_NE(services.log("coordinator").find("resumed from"), std::string::npos) << services.log("coordinator");
  }
  ASSERT_EQ(services.stop(), 0);
  EXPECT_NE(read_text_file(services.launcher_log).find(victim + " was restarted 1 time(s)"), std::string::npos)
      << read_text_file(services.launcher_log);
}

// A client killed mid-run and started again with the same run id: the coordinator, which kept
// the run going, answers each episode it had finished with the evaluator's record of it and
// runs only the rest; the second client's files are whole and identical to in-process.
using ServicesClientRestart = ServicesFaults;
TEST_F(ServicesClientRestart, AClientKilledMidRunAndStartedAgainGetsEveryRecord) {
  auto services = launch_services(dir_, write_services_config(dir_, setup()));
  auto first = start_submit(services);
  wait_until_mid_run(first);
  first.signal(SIGKILL);
  first.wait(10s);
  ASSERT_FALSE(std::filesystem::exists(dir_.path() / "out" / "episodes.jsonl")) << "the first client finished";
  auto again = start_submit(services);
  const auto result = finish_travel(again, dir_.file("submit.stderr"), 120s);
  expect_complete_and_identical(result);
  const std::string log = services.log("coordinator");
  EXPECT_NE(log.find("run drill opened again by client"), std::string::npos) << log;
  ASSERT_EQ(services.stop(), 0);
}

INSTANTIATE_TEST_SUITE_P(EachProcess, ServicesFaults,
                         ::testing::Values("grounding-0", "landmarks-0", "retrieval-0", "paths-0", "alignment-0",
                                           "evaluator", "broker", "coordinator"),
                         [](const auto& info) {
                           std::string name = info.param;
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

}  // namespace
}  // namespace travel::testing
