// travel-broker as a real process facing bad peers: garbage frames, oversized frames, signals.
#include <chrono>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "common/net/client.hpp"
#include "common/net/frames.hpp"
#include "common/net/service_process.hpp"
#include "tests/support/broker_processes.hpp"

namespace travel::testing {
namespace {

using namespace std::chrono_literals;
using net::Client;
using net::ClientOptions;

const std::vector<std::string> kFastHeartbeat{"--heartbeat-ms", "100", "--liveness", "3"};

std::size_t count_occurrences(const std::string& text, const std::string& needle) {
  std::size_t count = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    ++count;
  }
  return count;
}

TEST(BrokerRobustness, MalformedFramesAreLoggedAndTheBrokerKeepsServing) {
  TempDir dir;
  auto broker = start_broker(dir.file("broker.log"), kFastHeartbeat);
  auto echo = start_echo_worker(broker.endpoint, "w1", dir.file("w1.log"), kFastHeartbeat);

  zmq::context_t context;
  zmq::socket_t rogue(context, zmq::socket_type::dealer);
  rogue.set(zmq::sockopt::linger, 0);
  rogue.connect(broker.endpoint);
  const std::vector<std::vector<std::string>> garbage{
      {"garbage"},                                          // too few frames
      {"x", "MDPC02", "\x01", "echo", "1.1", "0", "body"},  // no empty delimiter
      {"", "MDPX99", "\x01", "echo"},                       // unknown header
      {"", "MDPW02", "\x09"},                               // unknown worker command
      {"", "MDPW02", "\x01"},                               // READY without a service
      {"", "MDPC02", "\x01", "echo"},                       // REQUEST missing frames
      {"", "MDPC02", "\x01", "echo", "1.1", "soon", "b"},   // ttl not a number
      {"", "MDPC02", "\x07", "echo", "1.1", "0", "body"},   // unknown client command
      {"", "MDPW02", "\x03", "client", "1.1", "reply"},     // REPLY from a stranger
      {std::string("\xff\x00\xfe", 3), "", "", "", "", "", "", "", ""},
  };
  for (const auto& message : garbage) {
    net::Frames frames;
    for (const auto& piece : message) frames.push_back(net::make_frame(piece));
    ASSERT_TRUE(zmq::send_multipart(rogue, frames));
  }

  Client client(context, ClientOptions{broker.endpoint, {2000ms, 1}});
  auto reply = client.request("echo", "still there?");
  ASSERT_TRUE(reply.ok()) << reply.status.message();
  EXPECT_EQ(reply.body, "w1:still there?");
  EXPECT_TRUE(broker.process.running());
  auto log = read_text_file(broker.log_path);
  EXPECT_GE(count_occurrences(log, "malformed message from peer"), 8u) << log;
}

TEST(BrokerRobustness, OversizedFrameIsRejectedAndTheBrokerKeepsServing) {
  TempDir dir;
  auto broker = start_broker(dir.file("broker.log"), {"--max-message-bytes", "65536"});
  auto echo = start_echo_worker(broker.endpoint, "w1", dir.file("w1.log"));

  zmq::context_t context;
  ClientOptions oversized_options{broker.endpoint, {500ms, 1}, 16 * 1024 * 1024};
  Client oversized(context, oversized_options);
  auto rejected = oversized.request("echo", std::string(256 * 1024, 'x'));
  // ZeroMQ drops the connection: the broker never holds the request, so it never names it.
  EXPECT_EQ(rejected.status.code(), travel::v1::STATUS_CODE_UNAVAILABLE);
  EXPECT_NE(rejected.status.message().find("no word from the broker"), std::string::npos) << rejected.status.message();

  Client normal(context, ClientOptions{broker.endpoint, {2000ms, 1}});
  auto reply = normal.request("echo", std::string(1024, 'y'));
  ASSERT_TRUE(reply.ok()) << reply.status.message();
  EXPECT_EQ(reply.body, "w1:" + std::string(1024, 'y'));
}

TEST(BrokerRobustness, BrokerAndWorkerExitCleanlyOnSigterm) {
  TempDir dir;
  auto broker = start_broker(dir.file("broker.log"), kFastHeartbeat);
  auto echo = start_echo_worker(broker.endpoint, "w1", dir.file("w1.log"), kFastHeartbeat);
  echo.signal(SIGTERM);
  EXPECT_EQ(echo.wait(2s), 0);
  broker.process.signal(SIGTERM);
  EXPECT_EQ(broker.process.wait(2s), 0);
}

TEST(BrokerRobustness, BindFailureIsReportedWithTheEndpoint) {
  TempDir dir;
  auto first = start_broker(dir.file("first.log"));
  auto second = ChildProcess::spawn(bin_path("travel-broker"), {"--bind", first.endpoint},
                                    {dir.file("second.log")});
  EXPECT_EQ(second.wait(5s), net::kExitFailed);
  EXPECT_NE(read_text_file(dir.file("second.log")).find(first.endpoint), std::string::npos);
}

}  // namespace
}  // namespace travel::testing
