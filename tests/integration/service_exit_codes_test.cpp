// Every service process starts up the same way (common/net/service_process.hpp): a usage error
// (an unknown option, an unknown --log-level) exits kExitFailed naming the option; --help
// exits 0.
#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/net/service_process.hpp"
#include "tests/support/broker_processes.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel::testing {
namespace {

using namespace std::chrono_literals;

class ServiceExitCodes : public ::testing::TestWithParam<std::string> {
 protected:
  // The options a process requires, so that the one under test is what is wrong.
  std::vector<std::string> with_required(std::vector<std::string> args) const {
    if (GetParam() == "travel-echo-worker") args.insert(args.begin(), {"--broker", "tcp://127.0.0.1:9"});
    return args;
  }
};

TEST_P(ServiceExitCodes, AUsageErrorExitsTwoAndNamesTheOption) {
  TempDir dir;
  auto process = ChildProcess::spawn(bin_path(GetParam()), with_required({"--no-such-option"}), {dir.file("usage.log")});
  EXPECT_EQ(process.wait(10s), net::kExitFailed);
  EXPECT_NE(read_text_file(dir.file("usage.log")).find("--no-such-option"), std::string::npos);
}

TEST_P(ServiceExitCodes, AnUnknownLogLevelIsAUsageError) {
  TempDir dir;
  auto process = ChildProcess::spawn(bin_path(GetParam()), with_required({"--log-level", "loud"}), {dir.file("level.log")});
  EXPECT_EQ(process.wait(10s), net::kExitFailed);
  EXPECT_NE(read_text_file(dir.file("level.log")).find("--log-level"), std::string::npos);
}

TEST_P(ServiceExitCodes, HelpExitsZero) {
  TempDir dir;
  auto process = ChildProcess::spawn(bin_path(GetParam()), {"--help"}, {dir.file("help.log")});
  EXPECT_EQ(process.wait(10s), 0);
}

INSTANTIATE_TEST_SUITE_P(EachServiceProcess, ServiceExitCodes,
                         ::testing::Values("travel-broker", "travel-coordinator", "travel-evaluator", "travel-landmarks",
                                           "travel-retrieval", "travel-paths", "travel-grounding", "travel-alignment",
                                           "travel-rating", "travel-echo-worker"),
                         [](const auto& info) {
                           std::string name = info.param.substr(std::string("travel-").size());
                           for (auto& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace travel::testing
