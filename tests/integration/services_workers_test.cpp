// The service pipeline's workers, with real processes on 127.0.0.1 ephemeral ports: a worker
// started after the coordinator is used, two grounding workers share the load, a stalled
// worker's requests are retried on another, and a crashed worker is restarted by the launcher.
#include <gtest/gtest.h>
#include <signal.h>

#include <map>
#include <regex>
#include <set>
#include <thread>

#include "tests/support/service_processes.hpp"

namespace travel::testing {
namespace {

using namespace std::chrono_literals;

class ServicesWorkers : public ::testing::Test {
 protected:
  void SetUp() override {
    TRAVEL_SKIP_WITHOUT_GLOVE();
    world_ = make_demo_world(dir_);
  }

  ChildProcess start_submit(const LaunchedServices& services, const std::string& out = "out") {
    return ChildProcess::spawn(bin_path("travel"),
                               {"submit", "--coordinator", services.coordinator, "--data", world_.string(), "--split",
                                "val_seen", "--out", dir_.file(out), "--timeout-s", "60"},
                               {dir_.file("submit.stderr")});
  }

  TempDir dir_;
  std::filesystem::path world_;
};

TEST_F(ServicesWorkers, WorkerStartedAfterTheCoordinatorIsUsed) {
  ServicesSetup c{.data_root = world_, .workers = "{grounding: 0}", .request_timeout_ms = 4000};
  auto services = launch_services(dir_, write_services_config(dir_, c), {"--log-level", "debug"});
  ASSERT_FALSE(services.broker.empty()) << read_text_file(services.launcher_log);
  auto submit = start_submit(services);
  // Until the broker holds a grounding request that no worker could take.
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (services.log("broker").find("for 'grounding' waits: no worker of it is registered") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline && submit.running())
    std::this_thread::sleep_for(20ms);
  ASSERT_NE(services.log("broker").find("for 'grounding' waits: no worker of it is registered"), std::string::npos)
      << services.log("broker");
  ASSERT_TRUE(submit.running());
  auto late = ChildProcess::spawn(bin_path("travel-grounding"),
                                  {"--config", dir_.file("services.yaml"), "--broker", services.broker},
                                  {dir_.file("late-grounding.log")});
  ASSERT_EQ(late.read_line(30s).value_or(""), "started grounding") << read_text_file(dir_.file("late-grounding.log"));

  const auto result = finish_travel(submit, dir_.file("submit.stderr"));
  EXPECT_EQ(result.status, 0) << result.stderr;
  EXPECT_NE(result.stdout.find("15 episodes (0 errors)"), std::string::npos) << result.stdout;
  late.signal(SIGTERM);
  ASSERT_EQ(late.wait(10s), 0);
  EXPECT_GT(requests_served(read_text_file(dir_.file("late-grounding.log"))).value_or(0), 0);
  EXPECT_EQ(services.stop(), 0);
}

TEST_F(ServicesWorkers, TwoGroundingWorkersShareTheLoad) {
  auto services = launch_services(dir_, write_services_config(dir_, {.data_root = world_}));
  auto submit = start_submit(services);
  const auto result = finish_travel(submit, dir_.file("submit.stderr"));
  ASSERT_EQ(result.status, 0) << result.stderr;
  ASSERT_EQ(services.stop(), 0) << read_text_file(services.launcher_log);
  const auto first = requests_served(services.log("grounding-0"));
  const auto second = requests_served(services.log("grounding-1"));
  ASSERT_TRUE(first && second) << services.log("grounding-0") << services.log("grounding-1");
  EXPECT_GT(*first, 0);
  EXPECT_GT(*second, 0);
}

// OpenCV's imgcodecs (~140 shared libraries) is loaded on first use of an image file only
// (common/images/image_files.hpp); a text-only pipeline never maps it in any process.
TEST_F(ServicesWorkers, TextOnlyServicesNeverLoadTheImageCodecs) {
  auto services = launch_services(dir_, write_services_config(dir_, {.data_root = world_}));
  auto submit = start_submit(services);
  const auto result = finish_travel(submit, dir_.file("submit.stderr"));
  ASSERT_EQ(result.status, 0) << result.stderr;
  // Every process the launcher started, as its log names them, is checked.
  std::map<std::string, pid_t> launched;
  const std::regex ready("(\\S+): ready \\(pid ([0-9]+)\\)");
  const std::string launcher_log = read_text_file(services.launcher_log);
  for (auto it = std::sregex_iterator(launcher_log.begin(), launcher_log.end(), ready); it != std::sregex_iterator(); ++it)
    launched[(*it)[1]] = static_cast<pid_t>(std::stol((*it)[2]));
  std::set<std::string> names;
  for (const auto& [name, pid] : launched) names.insert(name);
  EXPECT_EQ(names, (std::set<std::string>{"alignment-0", "broker", "coordinator", "evaluator", "grounding-0",
                                          "grounding-1", "landmarks-0", "paths-0", "retrieval-0"}))
      << launcher_log;
  for (const auto& [process, pid] : launched) {
    const std::string maps = read_text_file("/proc/" + std::to_string(pid) + "/maps");
    ASSERT_FALSE(maps.empty()) << process;
    EXPECT_EQ(maps.find("libopencv_imgcodecs"), std::string::npos) << process;
    EXPECT_EQ(maps.find("travel-image-codec"), std::string::npos) << process;
    EXPECT_NE(maps.find("libzmq"), std::string::npos) << process;  // the maps are the service's own
  }
  // The positive control: this test binary links the codecs, and its own maps show them.
  EXPECT_NE(read_text_file("/proc/self/maps").find("libopencv_imgcodecs"), std::string::npos);
  ASSERT_EQ(services.stop(), 0) << read_text_file(services.launcher_log);
}

TEST_F(ServicesWorkers, FrozenWorkersRequestsAreRedeliveredElsewhere) {
  // The broker keeps a silent worker for 2 s, then gives what it held to the other worker.
  ServicesSetup c{.data_root = world_, .heartbeat_ms = 500, .liveness = 4, .request_timeout_ms = 1500};
  auto services = launch_services(dir_, write_services_config(dir_, c), {"--log-level", "debug"});
  // "started" is printed before the worker's READY reaches the broker: wait for both to register.
  for (int i = 0; i < 100 && services.log("broker").find("ready for 'grounding' (2 registered)") == std::string::npos; ++i)
    std::this_thread::sleep_for(50ms);
  const auto stalled = services.pid_of("grounding-0");
  ASSERT_TRUE(stalled) << read_text_file(services.launcher_log);
  ::kill(*stalled, SIGSTOP);  // still registered, so the broker hands it requests it never answers
  auto submit = start_submit(services);
  const auto result = finish_travel(submit, dir_.file("submit.stderr"));
  for (int i = 0; i < 100 && services.log("broker").find("silent for") == std::string::npos; ++i)
    std::this_thread::sleep_for(50ms);
  ::kill(*stalled, SIGCONT);
  EXPECT_EQ(result.status, 0) << result.stderr;
  EXPECT_NE(result.stdout.find("15 episodes (0 errors)"), std::string::npos) << result.stdout;
  EXPECT_NE(services.log("broker").find("silent for"), std::string::npos) << "the stalled worker was not dropped";
  EXPECT_NE(services.log("broker").find("go to another worker"), std::string::npos) << "nothing was redelivered";
  ASSERT_EQ(services.stop(), 0);
  EXPECT_GT(requests_served(services.log("grounding-1")).value_or(0), 0);
}

TEST_F(ServicesWorkers, CrashedWorkerIsRestartedByTheLauncher) {
  auto services = launch_services(dir_, write_services_config(dir_, {.data_root = world_}));
  const auto first = services.pid_of("grounding-1");
  ASSERT_TRUE(first);
  ::kill(*first, SIGKILL);
  std::optional<pid_t> second;
  for (int i = 0; i < 200 && (!second || *second == *first); ++i) {
    std::this_thread::sleep_for(50ms);
    second = services.pid_of("grounding-1");
  }
  ASSERT_TRUE(second && *second != *first) << read_text_file(services.launcher_log);
  EXPECT_NE(read_text_file(services.launcher_log).find("grounding-1: killed by signal 9"), std::string::npos);
  EXPECT_NE(services.log("grounding-1").find("restart #1"), std::string::npos);

  auto submit = start_submit(services);
  const auto result = finish_travel(submit, dir_.file("submit.stderr"));
  EXPECT_EQ(result.status, 0) << result.stderr;
  ASSERT_EQ(services.stop(), 0);
  EXPECT_NE(read_text_file(services.launcher_log).find("grounding-1 was restarted 1 time(s)"), std::string::npos);
}

TEST_F(ServicesWorkers, SigtermStopsEveryProcess) {
  auto services = launch_services(dir_, write_services_config(dir_, {.data_root = world_}));
  std::vector<pid_t> pids;
  for (const char* name : {"broker", "evaluator", "coordinator", "landmarks-0", "retrieval-0", "paths-0", "grounding-0",
                           "grounding-1", "alignment-0"}) {
    const auto pid = services.pid_of(name);
    ASSERT_TRUE(pid) << name;
    pids.push_back(*pid);
  }
  ASSERT_EQ(services.stop(), 0);
  for (pid_t pid : pids) EXPECT_NE(::kill(pid, 0), 0) << "pid " << pid << " outlived the launcher";
  EXPECT_EQ(read_text_file(services.launcher_log).find("SIGKILL"), std::string::npos) << "a process ignored SIGTERM";
}

}  // namespace
}  // namespace travel::testing
