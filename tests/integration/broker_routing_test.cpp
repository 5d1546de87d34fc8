// travel-broker and travel-echo-worker as real processes; the test is the client.
#include <chrono>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <zmq.hpp>

#include "common/net/client.hpp"
#include "tests/support/broker_processes.hpp"

namespace travel::testing {
namespace {

using namespace std::chrono_literals;
using net::Client;
using net::ClientOptions;
using net::RetryPolicy;

const std::vector<std::string> kFastHeartbeat{"--heartbeat-ms", "100", "--liveness", "3"};
// The broker's: a worker that reports progress and makes none for 400 ms has stalled.
const std::vector<std::string> kBrokerTiming{"--heartbeat-ms", "100", "--liveness", "3", "--stall-timeout-ms", "400"};

std::vector<std::string> with_fast_heartbeat(std::vector<std::string> args) {
  args.insert(args.end(), kFastHeartbeat.begin(), kFastHeartbeat.end());
  return args;
}

class BrokerRouting : public ::testing::Test {
 protected:
  void SetUp() override { broker_ = start_broker(dir_.file("broker.log"), kBrokerTiming); }

  ChildProcess worker(const std::string& name, std::vector<std::string> args = {}) {
    return start_echo_worker(broker_.endpoint, name, dir_.file(name + ".log"),
                             with_fast_heartbeat(std::move(args)));
  }

  Client client(RetryPolicy retry) { return Client(context_, ClientOptions{broker_.endpoint, retry}); }

  // READY is asynchronous: wait until the broker knows a worker of `service`.
  void wait_until_registered(const std::string& service = "echo") {
    auto discovery = client({200ms, 1});
    auto deadline = std::chrono::steady_clock::now() + 3s;
    while (std::chrono::steady_clock::now() < deadline) {
      if (discovery.request(std::string(net::mdp::kServiceDiscovery), service).body == "200") return;
      std::this_thread::sleep_for(20ms);
    }
    FAIL() << "no worker of '" << service << "' registered";
  }
  // Until `log` holds `text` `times` times (a broker's "ready for 'echo' (2 registered", ...).
  static void wait_for_log(const std::string& log, const std::string& text, int times = 1) {
    const auto count = [&] {
      const std::string content = read_text_file(log);
      int n = 0;
      for (size_t at = content.find(text); at != std::string::npos; at = content.find(text, at + 1)) ++n;
      return n;
    };
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (count() < times && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
    ASSERT_GE(count(), times) << "'" << text << "' not in " << log << ":\n" << read_text_file(log);
  }

  TempDir dir_;
  zmq::context_t context_;
  BrokerProcess broker_;
};

TEST_F(BrokerRouting, RequestAndReplyMakeTheRoundTrip) {
  auto echo = worker("w1");
  auto reply = client({2000ms, 1}).request("echo", "hello");
  ASSERT_TRUE(reply.ok()) << reply.status.message();
  EXPECT_EQ(reply.body, "w1:hello");
}

TEST_F(BrokerRouting, RequestWaitsForAWorkerThatStartsLater) {
  auto early = client({3000ms, 1});
  auto id = early.send("echo", "patient");
  EXPECT_TRUE(early.poll(300ms).empty());
  auto late = worker("late");
  auto replies = early.poll(2000ms);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].id, id);
  ASSERT_TRUE(replies[0].ok()) << replies[0].status.message();
  EXPECT_EQ(replies[0].body, "late:patient");
}

TEST_F(BrokerRouting, TwoWorkersShareTheLoad) {
  auto first = worker("w1", {"--delay-ms", "20"});
  auto second = worker("w2", {"--delay-ms", "20"});
  wait_until_registered();
  auto fan_out = client({3000ms, 1});
  for (int i = 0; i < 20; ++i) fan_out.send("echo", std::to_string(i));
  std::set<std::string> answered_by;
  int completed = 0;
  auto deadline = std::chrono::steady_clock::now() + 3s;
  while (completed < 20 && std::chrono::steady_clock::now() < deadline) {
    for (const auto& reply : fan_out.poll(200ms)) {
      ASSERT_TRUE(reply.ok()) << reply.status.message();
      answered_by.insert(reply.body.substr(0, reply.body.find(':')));
      ++completed;
    }
  }
  EXPECT_EQ(completed, 20);
  EXPECT_EQ(answered_by, (std::set<std::string>{"w1", "w2"}));
}

TEST_F(BrokerRouting, StalledWorkersRequestGoesToAnotherWorkerWithoutTheClientSendingItAgain) {
  auto stalled = worker("stalled", {"--delay-ms", "5000", "--report-progress"});
  wait_until_registered();
  auto healthy = worker("healthy");
  wait_for_log(broker_.log_path, "ready for 'echo' (2 registered");  // the stalled one stays first in line (LRU)
  auto reply = client({300ms, 3}).request("echo", "x");
  ASSERT_TRUE(reply.ok()) << reply.status.message();
  EXPECT_EQ(reply.body, "healthy:x");
  EXPECT_EQ(reply.attempts, 1);
  const auto log = read_text_file(broker_.log_path);
  EXPECT_NE(log.find("made no progress"), std::string::npos) << log;
}

TEST_F(BrokerRouting, SlowWorkerThatHeartbeatsKeepsItsRequestPastTheClientTimeout) {
  auto slow = worker("slow", {"--delay-ms", "1200"});  // no progress reports: judged by heartbeats
  wait_until_registered();
  auto other = worker("other");
  wait_for_log(broker_.log_path, "ready for 'echo' (2 registered");
  auto reply = client({300ms, 2}).request("echo", "x");
  ASSERT_TRUE(reply.ok()) << reply.status.message();
  EXPECT_EQ(reply.body, "slow:x");
  EXPECT_EQ(reply.attempts, 1);
}

TEST_F(BrokerRouting, WorkerKilledMidRequestIsDroppedAndTheRequestRedeliveredElsewhere) {
  auto victim = worker("victim", {"--delay-ms", "5000"});
  wait_until_registered();
  auto retrying = client({800ms, 3});
  auto id = retrying.send("echo", "x");
  EXPECT_TRUE(retrying.poll(200ms).empty());  // the victim holds it now
  victim.signal(SIGKILL);
  ASSERT_TRUE(victim.wait(1s).has_value());
  auto survivor = worker("survivor");
  auto replies = retrying.poll(3000ms);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].id, id);
  ASSERT_TRUE(replies[0].ok()) << replies[0].status.message();
  EXPECT_EQ(replies[0].body, "survivor:x");
  EXPECT_EQ(replies[0].attempts, 1);  // the broker redelivered it; the client sent it once
  const auto log = read_text_file(broker_.log_path);
  EXPECT_NE(log.find("go to another worker"), std::string::npos) << log;  // found silent or unreachable
}

TEST_F(BrokerRouting, ARequestThatKillsEveryWorkerFailsAfterTheRedeliveryLimit) {
  BrokerProcess strict = start_broker(dir_.file("strict.log"), with_fast_heartbeat({"--max-redeliveries", "1"}));
  auto first = start_echo_worker(strict.endpoint, "a", dir_.file("a.log"), with_fast_heartbeat({"--delay-ms", "5000"}));
  Client requester(context_, ClientOptions{strict.endpoint, {2000ms, 2}});
  const auto id = requester.send("echo", "poison");
  EXPECT_TRUE(requester.poll(200ms).empty());
  first.signal(SIGKILL);
  ASSERT_TRUE(first.wait(1s).has_value());
  auto second = start_echo_worker(strict.endpoint, "b", dir_.file("b.log"), with_fast_heartbeat({"--delay-ms", "5000"}));
  // The first is found silent and the request goes to the second once it has registered.
  wait_for_log(dir_.file("strict.log"), "go to another worker");
  wait_for_log(dir_.file("strict.log"), "ready for 'echo' (", 2);
  second.signal(SIGKILL);
  ASSERT_TRUE(second.wait(1s).has_value());
  const auto replies = requester.poll(3000ms);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].id, id);
  EXPECT_EQ(replies[0].status.code(), travel::v1::STATUS_CODE_UNAVAILABLE);
  EXPECT_NE(replies[0].status.message().find("lost 2 times"), std::string::npos) << replies[0].status.message();
}

TEST_F(BrokerRouting, WorkerReconnectsAfterTheBrokerRestarts) {
  // On an ipc path of this test's own, which no other test can take while the broker is down
  // (a tcp port given back could be).
  broker_.process.kill();
  const std::string endpoint = "ipc://" + dir_.file("broker.ipc");
  broker_ = start_broker(dir_.file("broker-first.log"), kFastHeartbeat, endpoint);
  auto echo = worker("w1");
  ASSERT_TRUE(client({2000ms, 1}).request("echo", "before").ok());

  broker_.process.kill();  // SIGKILL, and waited for
  broker_ = start_broker(dir_.file("broker-restarted.log"), kFastHeartbeat, endpoint);

  auto reply = client({500ms, 8}).request("echo", "after");
  ASSERT_TRUE(reply.ok()) << reply.status.message();
  EXPECT_EQ(reply.body, "w1:after");
  EXPECT_NE(read_text_file(dir_.file("w1.log")).find("reconnect"), std::string::npos);
}

}  // namespace
}  // namespace travel::testing
