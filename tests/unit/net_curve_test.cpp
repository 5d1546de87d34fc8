// CURVE: key files, the allow-list, the plain-tcp rule, and broker / worker / client over real
// CURVE sockets on loopback (threads of one process, the broker on a context of its own with
// its ZAP handler).
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/config/config.hpp"
#include "common/core/error.hpp"
#include "common/net/broker.hpp"
#include "common/net/client.hpp"
#include "common/net/curve.hpp"
#include "common/net/worker.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel::net {
namespace {

using namespace std::chrono_literals;
using travel::testing::TempDir;

constexpr mdp::Heartbeat kFastHeartbeat{50ms, 6};

// Keeps every log line so a test can look for the broker's refusal.
class CapturingSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  bool contains(const std::string& text) {
    std::lock_guard lock(mutex_);
    for (const auto& line : lines_)
      if (line.find(text) != std::string::npos) return true;
    return false;
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& message) override {
    lines_.emplace_back(message.payload.data(), message.payload.size());
  }
  void flush_() override {}

 private:
  std::vector<std::string> lines_;
};

template <typename Options>
Options with_endpoint(const std::string& endpoint) {
  Options options;
  options.endpoint = endpoint;
  return options;
}

template <typename Options>
Options with_broker(const std::string& endpoint) {
  Options options;
  options.broker_endpoint = endpoint;
  return options;
}

bool eventually(const std::function<bool()>& condition) {
  for (auto until = std::chrono::steady_clock::now() + 2s; std::chrono::steady_clock::now() < until;) {
    if (condition()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return condition();
}

void write_text(const std::filesystem::path& file, const std::string& text) { std::ofstream(file) << text; }

TEST(CurveKeys, KeygenWritesASecretFileOnlyItsOwnerReadsAndAPublicKeyThatMatches) {
  if (!curve_available()) GTEST_SKIP() << "libzmq without CURVE";
  TempDir dir;
  const auto keys = generate_curve_key_pair();
  write_curve_key_pair(dir.path() / "keys" / "worker", keys);
  struct stat info {};
  ASSERT_EQ(::stat((dir.path() / "keys/worker.key").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600);
  const auto read = read_curve_secret_key_file(dir.path() / "keys/worker.key");
  EXPECT_EQ(read.secret_key, keys.secret_key);
  EXPECT_EQ(read.public_key, keys.public_key);  // derived from the secret key
  EXPECT_EQ(read_curve_public_key_file(dir.path() / "keys/worker.pub"), keys.public_key);
  EXPECT_THROW(write_curve_key_pair(dir.path() / "keys" / "worker", generate_curve_key_pair()), Error);
}

TEST(CurveKeys, BadKeyFilesAndAllowListLinesAreNamed) {
  TempDir dir;
  write_text(dir.path() / "bad.pub", "not a key\n");
  try {
    read_curve_public_key_file(dir.path() / "bad.pub");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.pub"), std::string::npos) << e.what();
  }
  const auto good = generate_curve_key_pair().public_key;
  write_text(dir.path() / "allow", "# servers\n" + good + "  # broker\n\nshort-key\n");
  try {
    read_curve_allow_list(dir.path() / "allow");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("allow:4"), std::string::npos) << e.what();
  }
  write_text(dir.path() / "allow", "# servers\n" + good + "  # broker\n\n");
  EXPECT_EQ(read_curve_allow_list(dir.path() / "allow"), std::set<std::string>{good});
  // Z85 uses '#' (never first: the first digit of a 32-bit group is at most 82 of 85): a key
  // that holds one is a key, and what follows its '#' is no comment.
  std::string hashed;
  for (int tries = 0; tries < 1000 && hashed.find('#') == std::string::npos; ++tries) {
    char public_key[41], secret_key[41];
    ASSERT_EQ(zmq_curve_keypair(public_key, secret_key), 0);
    hashed = public_key;
  }
  ASSERT_NE(hashed.find('#'), std::string::npos) << "no key with a '#' in 1000";
  ASSERT_NE(hashed.front(), '#');
  write_text(dir.path() / "allow", hashed + "\n#comment\n" + good + " # with a comment\n");
  EXPECT_EQ(read_curve_allow_list(dir.path() / "allow"), (std::set<std::string>{hashed, good}));
  EXPECT_THROW(load_curve_security({.secret_key = {}, .server_public_key = dir.path() / "x.pub", .allow_list = {}}), Error);
}

TEST(CurveEndpoints, OnlyLoopbackTcpAndIpcCountAsLoopback) {
  for (const char* e : {"tcp://127.0.0.1:5555", "tcp://127.8.9.10:*", "tcp://localhost:1", "tcp://[::1]:5555",
                        "ipc:///tmp/x.ipc", "inproc://a", "tcp://10.0.0.5;127.0.0.1:5555"})
    EXPECT_TRUE(is_loopback_endpoint(e)) << e;
  for (const char* e : {"tcp://*:5555", "tcp://0.0.0.0:5555", "tcp://10.0.0.5:5555", "tcp://eth0:5555",
                        "tcp://broker.example:5555", "tcp://[fe80::1]:5555", "tcp://128.0.0.1:1", "ws://127.0.0.1:1"})
    EXPECT_FALSE(is_loopback_endpoint(e)) << e;
}

TEST(CurveEndpoints, PlainTcpOffLoopbackIsRefusedNamingTheEndpoint) {
  zmq::context_t context;
  auto expect_refused = [](auto make, const std::string& endpoint) {
    try {
      make();
      FAIL() << "plain tcp on " << endpoint << " was allowed";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(endpoint), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("services.security"), std::string::npos) << e.what();
    }
  };
  expect_refused([&] { Broker broker(context, with_endpoint<BrokerOptions>("tcp://0.0.0.0:*")); }, "tcp://0.0.0.0:*");
  // 192.0.2.0/24 is TEST-NET-1: nothing is sent there, the constructors refuse before connecting.
  expect_refused([&] { Client client(context, with_broker<ClientOptions>("tcp://192.0.2.1:5555")); },
                 "tcp://192.0.2.1:5555");
  expect_refused([&] { Worker worker(context, with_broker<WorkerOptions>("tcp://192.0.2.1:5555"),
                                     [](std::string_view) { return std::string(); }); },
                 "tcp://192.0.2.1:5555");
}

TEST(CurveConfig, ServicesSecurityIsReadAndUnknownKeysAreRejected) {
  const auto config = parse_config("services:\n  security:\n    secret_key: k/w.key\n    server_public_key: k/b.pub\n"
                                   "    allow_list: k/allowed\n",
                                   "c.yaml");
  EXPECT_EQ(config.services.security.secret_key, "k/w.key");
  EXPECT_EQ(config.services.security.server_public_key, "k/b.pub");
  EXPECT_EQ(config.services.security.allow_list, "k/allowed");
  try {
    parse_config("services:\n  security:\n    public_key: x\n", "c.yaml");
    FAIL() << "unknown key accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("services.security.public_key"), std::string::npos) << e.what();
  }
}

// A CURVE broker on loopback; workers and clients with their own key pairs.
class CurveBroker : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!curve_available()) GTEST_SKIP() << "libzmq without CURVE";
    sink_ = std::make_shared<CapturingSink>();
    spdlog::default_logger()->sinks().push_back(sink_);
    server_ = generate_curve_key_pair();
    allowed_worker_ = generate_curve_key_pair();
    allowed_client_ = generate_curve_key_pair();
    stranger_ = generate_curve_key_pair();
    write_text(dir_.path() / "allowed", "# the keys the broker accepts\n" + allowed_worker_.public_key + "\n" +
                                            allowed_client_.public_key + "\n");
    auto options = with_endpoint<BrokerOptions>("tcp://127.0.0.1:*");
    options.heartbeat = kFastHeartbeat;
    options.unserved_timeout = 2000ms;  // a request for a service nobody serves fails after 2 s, not 30
    options.security = {server_, "", dir_.path() / "allowed"};
    broker_ = std::make_unique<Broker>(broker_context_, options);
    broker_thread_ = std::thread([this] { broker_->run(); });
  }

  void TearDown() override {
    for (auto& worker : workers_) worker->stop();
    for (auto& thread : worker_threads_) thread.join();
    if (broker_) broker_->stop();
    if (broker_thread_.joinable()) broker_thread_.join();
    if (sink_) {
      auto& sinks = spdlog::default_logger()->sinks();
      sinks.erase(std::remove(sinks.begin(), sinks.end(), sink_), sinks.end());
    }
  }

  CurveSecurity as(const CurveKeyPair& keys, const std::string& server_public_key) {
    return {keys, server_public_key, {}};
  }

  Worker& start_worker(const CurveSecurity& security, std::string reply) {
    WorkerOptions options;
    options.broker_endpoint = broker_->endpoint();
    options.service = "echo";
    options.heartbeat = kFastHeartbeat;
    options.reconnect_delay = 20ms;
    options.security = security;
    workers_.push_back(std::make_unique<Worker>(context_, options, [reply](std::string_view) { return reply; }));
    Worker& worker = *workers_.back();
    worker_threads_.emplace_back([&worker] { worker.run(); });
    return worker;
  }

  Client make_client(const CurveSecurity& security, RetryPolicy retry = {1500ms, 2}) {
    ClientOptions options{broker_->endpoint(), retry};
    options.security = security;
    return Client(context_, options);
  }

  bool wait_for_log(const std::string& text, std::chrono::milliseconds limit = 5000ms) {
    for (auto until = std::chrono::steady_clock::now() + limit; std::chrono::steady_clock::now() < until;) {
      if (sink_->contains(text)) return true;
      std::this_thread::sleep_for(20ms);
    }
    return false;
  }

  TempDir dir_;
  std::shared_ptr<CapturingSink> sink_;
  CurveKeyPair server_, allowed_worker_, allowed_client_, stranger_;
  zmq::context_t broker_context_, context_;
  std::unique_ptr<Broker> broker_;
  std::thread broker_thread_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::vector<std::thread> worker_threads_;
};

TEST_F(CurveBroker, AnAllowedWorkerServesAnAllowedClient) {
  Worker& worker = start_worker(as(allowed_worker_, server_.public_key), "served");
  auto client = make_client(as(allowed_client_, server_.public_key));
  const auto reply = client.request("echo", "hello");
  ASSERT_TRUE(reply.ok()) << reply.status.message();
  EXPECT_EQ(reply.body, "served");
  EXPECT_TRUE(eventually([&] { return worker.counters().requests_served == 1; }));  // counted after the reply
}

TEST_F(CurveBroker, AWorkerNotOnTheAllowListIsRefusedLoggedAndNeverGetsARequest) {
  Worker& stranger = start_worker(as(stranger_, server_.public_key), "stranger");
  ASSERT_TRUE(wait_for_log("refused CURVE peer 127.0.0.1 with public key " + stranger_.public_key))
      << "no refusal naming the stranger's address and key in the broker's log";
  Worker& allowed = start_worker(as(allowed_worker_, server_.public_key), "allowed");
  auto client = make_client(as(allowed_client_, server_.public_key));
  for (int i = 0; i < 20; ++i) {
    const auto reply = client.request("echo", "n" + std::to_string(i));
    ASSERT_TRUE(reply.ok()) << reply.status.message();
    EXPECT_EQ(reply.body, "allowed");
  }
  EXPECT_EQ(stranger.counters().requests_served, 0u);
  EXPECT_TRUE(eventually([&] { return allowed.counters().requests_served == 20; }));
}

TEST_F(CurveBroker, AClientNotOnTheAllowListGetsNoReply) {
  Worker& worker = start_worker(as(allowed_worker_, server_.public_key), "served");
  // The positive control first: the same worker serves a client whose key is allowed.
  auto allowed = make_client(as(allowed_client_, server_.public_key));
  const auto served = allowed.request("echo", "hello");
  ASSERT_TRUE(served.ok()) << served.status.message();
  ASSERT_EQ(served.body, "served");

  auto client = make_client(as(stranger_, server_.public_key), {300ms, 2});
  const auto reply = client.request("echo", "hello");
  // Refused at the handshake, so the broker never hears of it: the client's own "no word" after
  // its two attempts, not a reply from the broker or the worker.
  EXPECT_EQ(reply.status.code(), travel::v1::STATUS_CODE_UNAVAILABLE) << reply.status.message();
  EXPECT_NE(reply.status.message().find("no word from the broker"), std::string::npos) << reply.status.message();
  EXPECT_EQ(reply.attempts, 2);
  EXPECT_TRUE(reply.body.empty()) << reply.body;
  EXPECT_TRUE(wait_for_log("refused CURVE peer 127.0.0.1 with public key " + stranger_.public_key))
      << "no refusal naming the stranger's address and key in the broker's log";
  EXPECT_EQ(broker_->counters().requests_received, 1u) << "the stranger's request reached the broker";
  EXPECT_TRUE(eventually([&] { return worker.counters().requests_served == 1; }));
}

TEST_F(CurveBroker, AWrongServerKeyNeverConnects) {
  const auto impostor = generate_curve_key_pair().public_key;  // not the broker's
  Worker& misled = start_worker(as(allowed_worker_, impostor), "misled");
  auto misled_client = make_client(as(allowed_client_, impostor), {300ms, 2});
  EXPECT_FALSE(misled_client.request("echo", "hello").ok());
  // The right key with the same key pair works, so it was the server key that failed.
  start_worker(as(allowed_worker_, server_.public_key), "served");
  auto client = make_client(as(allowed_client_, server_.public_key), {300ms, 5});
  const auto reply = client.request("echo", "hello");
  ASSERT_TRUE(reply.ok()) << reply.status.message();
  EXPECT_EQ(reply.body, "served");
  EXPECT_EQ(misled.counters().requests_served, 0u);
}

TEST_F(CurveBroker, APlainWorkerIsNotServedByACurveBroker) {
  Worker& plain = start_worker(CurveSecurity{}, "plain");  // loopback, so allowed to try
  auto client = make_client(as(allowed_client_, server_.public_key), {300ms, 2});
  const auto refused = client.request("echo", "hello");
  EXPECT_EQ(refused.status.code(), travel::v1::STATUS_CODE_UNAVAILABLE) << refused.status.message();
  EXPECT_NE(refused.status.message().find("no worker of service 'echo' was registered"), std::string::npos)
      << "the plain worker registered: " << refused.status.message();
  EXPECT_EQ(plain.counters().requests_served, 0u);
  // The positive control: the same client, and a worker of the same service with keys, is served.
  Worker& keyed = start_worker(as(allowed_worker_, server_.public_key), "keyed");
  auto patient = make_client(as(allowed_client_, server_.public_key), {1500ms, 2});
  const auto served = patient.request("echo", "hello");
  ASSERT_TRUE(served.ok()) << served.status.message();
  EXPECT_EQ(served.body, "keyed");
  EXPECT_TRUE(eventually([&] { return keyed.counters().requests_served >= 1; }));
  EXPECT_EQ(plain.counters().requests_served, 0u);
}

TEST(CurveServer, ACurveServerWithoutAnAllowListIsRefused) {
  if (!curve_available()) GTEST_SKIP() << "libzmq without CURVE";
  zmq::context_t context;
  auto options = with_endpoint<BrokerOptions>("tcp://127.0.0.1:*");
  options.security.keys = generate_curve_key_pair();
  EXPECT_THROW(Broker(context, options), Error);
}

}  // namespace
}  // namespace travel::net
