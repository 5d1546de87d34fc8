// Broker, workers and client in one process (threads), over real TCP sockets on ephemeral ports.
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <future>
#include <zmq.hpp>

#include "common/net/broker.hpp"
#include "common/net/client.hpp"
#include "common/net/frames.hpp"
#include "common/net/service_error.hpp"
#include "common/net/worker.hpp"

namespace travel::net {
namespace {

using namespace std::chrono_literals;

constexpr mdp::Heartbeat kFastHeartbeat{50ms, 6};  // 300 ms of silence: robust on a loaded machine

class NetBroker : public ::testing::Test {
 protected:
  void start_broker(BrokerOptions options = {}) {
    options.endpoint = "tcp://127.0.0.1:*";
    options.heartbeat = kFastHeartbeat;
    broker_ = std::make_unique<Broker>(context_, options);
    broker_thread_ = std::thread([this] { broker_->run(); });
  }

  Worker& start_worker(const std::string& service, RequestHandler handler) {
    WorkerOptions options{broker_->endpoint(), service, kFastHeartbeat, 20ms};
    workers_.push_back(std::make_unique<Worker>(context_, options, std::move(handler)));
    Worker& worker = *workers_.back();
    worker_threads_.emplace_back([&worker] { worker.run(); });
    return worker;
  }

  template <typename Handler>
  Worker& start_batch_worker(const std::string& service, Handler handler, std::size_t max_batch) {
    WorkerOptions options{broker_->endpoint(), service, kFastHeartbeat, 20ms};
    options.max_batch = max_batch;
    workers_.push_back(std::make_unique<Worker>(context_, options, std::move(handler)));
    Worker& worker = *workers_.back();
    worker_threads_.emplace_back([&worker] { worker.run(); });
    return worker;
  }

  Client make_client(RetryPolicy retry = {1000ms, 2}) {
    return Client(context_, ClientOptions{broker_->endpoint(), retry});
  }

  void TearDown() override {
    for (auto& worker : workers_) worker->stop();
    for (auto& thread : worker_threads_) thread.join();
    if (broker_) broker_->stop();
    if (broker_thread_.joinable()) broker_thread_.join();
  }

  zmq::context_t context_;
  std::unique_ptr<Broker> broker_;
  std::thread broker_thread_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::vector<std::thread> worker_threads_;
};

std::string echo(std::string_view body) { return "echo:" + std::string(body); }

BatchHandler recording_echo_ignored() {
  return [](const std::vector<std::string_view>& bodies) {
    std::vector<HandlerOutcome> out;
    for (auto body : bodies) out.push_back({std::nullopt, echo(body)});
    return out;
  };
}

// A worker that says READY and then nothing is dropped once liveness x interval has passed, and
// not before: timed for two settings of the same interval, so the liveness is what counts.
TEST(BrokerHeartbeat, ASilentWorkerIsDroppedAfterLivenessTimesTheIntervalAndNotBefore) {
  for (const mdp::Heartbeat heartbeat : {mdp::Heartbeat{40ms, 4}, mdp::Heartbeat{40ms, 12}}) {
    SCOPED_TRACE(std::to_string(heartbeat.liveness) + " x 40 ms");
    zmq::context_t context;
    BrokerOptions options;
    options.endpoint = "tcp://127.0.0.1:*";
    options.heartbeat = heartbeat;
    Broker broker(context, options);
    std::thread thread([&] { broker.run(); });
    zmq::socket_t silent(context, zmq::socket_type::dealer);
    silent.set(zmq::sockopt::linger, 0);
    silent.connect(broker.endpoint());
    auto ready = make_frames({"", mdp::kWorkerHeader, "", "quiet"});
    ready[2] = make_command_frame(static_cast<std::uint8_t>(mdp::WorkerCommand::kReady));
    const auto sent = std::chrono::steady_clock::now();
    ASSERT_TRUE(try_send(silent, ready));
    while (broker.counters().workers_expired == 0 && std::chrono::steady_clock::now() - sent < 10s)
      std::this_thread::sleep_for(2ms);
    const auto dropped_after = std::chrono::steady_clock::now() - sent;
    broker.stop();
    thread.join();
    ASSERT_EQ(broker.counters().workers_expired, 1u) << "never dropped";
    EXPECT_GE(dropped_after, heartbeat.interval * heartbeat.liveness);
    // The broker looks once an interval; 2 s more is room for a loaded machine.
    EXPECT_LT(dropped_after, heartbeat.interval * (heartbeat.liveness + 1) + 2s);
  }
}

TEST_F(NetBroker, RequestReachesTheWorkerAndTheReplyComesBack) {
  start_broker();
  start_worker("echo", echo);
  auto client = make_client();
  auto reply = client.request("echo", "hello");
  ASSERT_TRUE(reply.ok()) << reply.status.message();
  EXPECT_EQ(reply.body, "echo:hello");
  EXPECT_EQ(reply.service, "echo");
  EXPECT_EQ(reply.attempts, 1);
}

TEST_F(NetBroker, ManyRequestsInFlightAllCompleteWithTheirOwnReplies) {
  start_broker();
  for (int i = 0; i < 3; ++i) start_worker("echo", echo);
  auto client = make_client();
  std::map<RequestId, std::string> expected;
  for (int i = 0; i < 200; ++i) {
    auto body = "n" + std::to_string(i);
    expected[client.send("echo", body)] = "echo:" + body;
  }
  EXPECT_EQ(client.in_flight(), 200u);
  std::size_t completed = 0;
  auto deadline = std::chrono::steady_clock::now() + 5s;
  while (completed < expected.size() && std::chrono::steady_clock::now() < deadline) {
    for (const auto& reply : client.poll(100ms)) {
      ASSERT_TRUE(reply.ok()) << reply.status.message();
      EXPECT_EQ(reply.body, expected.at(reply.id));
      ++completed;
    }
  }
  EXPECT_EQ(completed, expected.size());
  EXPECT_EQ(client.in_flight(), 0u);
}

TEST_F(NetBroker, HandlerExceptionBecomesAnErrorReplyAndTheWorkerKeepsServing) {
  start_broker();
  start_worker("picky", [](std::string_view body) -> std::string {
    if (body == "bad-proto") throw ServiceError(travel::v1::STATUS_CODE_INVALID_ARGUMENT, "nope");
    if (body == "crash") throw std::runtime_error("boom");
    return "fine";
  });
  auto client = make_client();
  auto invalid = client.request("picky", "bad-proto");
  EXPECT_EQ(invalid.status.code(), travel::v1::STATUS_CODE_INVALID_ARGUMENT);
  EXPECT_EQ(invalid.status.message(), "nope");
  auto crashed = client.request("picky", "crash");
  EXPECT_EQ(crashed.status.code(), travel::v1::STATUS_CODE_INTERNAL);
  EXPECT_NE(crashed.status.message().find("boom"), std::string::npos);
  EXPECT_EQ(crashed.attempts, 1);  // a failing handler is not retried
  EXPECT_EQ(client.request("picky", "ok").body, "fine");
}

TEST_F(NetBroker, FullQueueRefusesTheNextRequestAtOnce) {
  BrokerOptions options;
  options.max_queued_requests = 2;
  start_broker(options);
  auto client = make_client({2000ms, 1});
  client.send("nobody", "1");
  client.send("nobody", "2");
  auto third = client.send("nobody", "3");
  auto replies = client.poll(1000ms);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].id, third);
  EXPECT_EQ(replies[0].status.code(), travel::v1::STATUS_CODE_RESOURCE_EXHAUSTED);
  EXPECT_NE(replies[0].status.message().find("full"), std::string::npos);
}

TEST_F(NetBroker, QueuedRequestWaitsForAWorkerPastItsTimeoutWithoutBeingSentAgain) {
  start_broker();
  // The client gives up after 2 x 300 ms without word of it; the broker's heartbeats (every
  // 50 ms, six to a timeout: room for a loaded machine) keep naming it for 2.5 times that.
  auto client = make_client({300ms, 2});
  const RequestId id = client.send("late", "x");
  EXPECT_TRUE(client.poll(1500ms).empty());
  start_worker("late", echo);
  const auto replies = client.poll(3000ms);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].id, id);
  ASSERT_TRUE(replies[0].ok()) << replies[0].status.message();
  EXPECT_EQ(replies[0].attempts, 1);
  EXPECT_EQ(broker_->counters().requests_received, 1u);
}

TEST_F(NetBroker, RequestPastItsEndToEndDeadlineFailsWithDeadlineExceeded) {
  start_broker();
  RetryPolicy policy{1000ms, 2};
  policy.deadline = 150ms;
  auto client = make_client(policy);
  auto started = std::chrono::steady_clock::now();
  auto reply = client.request("nobody", "x");
  auto took = std::chrono::steady_clock::now() - started;
  EXPECT_EQ(reply.status.code(), travel::v1::STATUS_CODE_DEADLINE_EXCEEDED);
  EXPECT_NE(reply.status.message().find("deadline"), std::string::npos) << reply.status.message();
  EXPECT_EQ(reply.attempts, 1);
  EXPECT_GE(took, 150ms);
  EXPECT_LT(took, 1000ms);
}

TEST_F(NetBroker, RequestOfAServiceWithoutWorkersFailsWithUnavailableAfterTheUnservedTimeout) {
  BrokerOptions options;
  options.unserved_timeout = 200ms;
  start_broker(options);
  auto client = make_client({100ms, 2});
  auto started = std::chrono::steady_clock::now();
  auto reply = client.request("nobody", "x");
  EXPECT_EQ(reply.status.code(), travel::v1::STATUS_CODE_UNAVAILABLE);
  EXPECT_NE(reply.status.message().find("no worker of service 'nobody'"), std::string::npos) << reply.status.message();
  EXPECT_EQ(reply.attempts, 1);
  EXPECT_GE(std::chrono::steady_clock::now() - started, 200ms);
  EXPECT_EQ(broker_->counters().requests_rejected, 1u);
}

TEST_F(NetBroker, ABusyWorkersRequestIsNeitherResentNorAnsweredTwice) {
  start_broker();
  std::atomic<int> calls{0};
  start_worker("slow", [&](std::string_view body) {
    ++calls;
    std::this_thread::sleep_for(1200ms);
    return echo(body);
  });
  start_worker("slow", [&](std::string_view body) {
    ++calls;
    std::this_thread::sleep_for(1200ms);
    return echo(body);
  });
  // 2 x 300 ms is half the work: only the heartbeats (every 50 ms) saying it is held keep the
  // client from sending it again.
  auto client = make_client({300ms, 2});
  auto reply = client.request("slow", "x");
  ASSERT_TRUE(reply.ok()) << reply.status.message();
  EXPECT_EQ(reply.attempts, 1);
  EXPECT_EQ(calls.load(), 1);
  EXPECT_EQ(client.late_replies_dropped(), 0u);
}

TEST_F(NetBroker, ARequestSentAgainIsReplacedWhileQueuedAndLeftWithTheWorkerThatHoldsIt) {
  start_broker();
  zmq::socket_t peer(context_, zmq::socket_type::dealer);
  peer.set(zmq::sockopt::linger, 0);
  peer.connect(broker_->endpoint());
  auto request = [&](const std::string& id, const std::string& body) {
    Frames message;
    for (std::string_view frame : {std::string_view(""), mdp::kClientHeader}) message.push_back(make_frame(frame));
    message.push_back(make_command_frame(static_cast<std::uint8_t>(mdp::ClientCommand::kRequest)));
    for (const auto& frame : {std::string("held"), id, std::string("0"), body}) message.push_back(make_frame(frame));
    ASSERT_TRUE(try_send(peer, message));
  };
  // Queued (no worker yet): the second copy replaces the first.
  request("7", "first");
  request("7", "second");
  auto deadline = std::chrono::steady_clock::now() + 5s;
  while (broker_->counters().requests_received < 2 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(5ms);
  std::mutex mutex;
  std::vector<std::string> handled;
  start_worker("held", [&](std::string_view body) {
    {
      std::lock_guard lock(mutex);
      handled.emplace_back(body);
    }
    std::this_thread::sleep_for(300ms);
    return echo(body);
  });
  deadline = std::chrono::steady_clock::now() + 5s;
  while (broker_->counters().requests_dispatched < 1 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(5ms);
  // Held by the worker: a third copy is dropped, not handed to the worker again.
  request("7", "third");
  std::vector<std::string> replies;
  deadline = std::chrono::steady_clock::now() + 5s;
  while (replies.empty() && std::chrono::steady_clock::now() < deadline) {
    zmq::pollitem_t items[] = {{peer.handle(), 0, ZMQ_POLLIN, 0}};
    zmq::poll(items, 1, 50ms);
    while (auto frames = try_receive(peer))
      if (command_byte((*frames)[2]) == static_cast<std::uint8_t>(mdp::ClientCommand::kReply))
        replies.emplace_back(frame_view((*frames)[5]));
  }
  EXPECT_EQ(replies, (std::vector<std::string>{"echo:second"}));
  std::lock_guard lock(mutex);
  EXPECT_EQ(handled, (std::vector<std::string>{"second"}));
  EXPECT_EQ(broker_->counters().duplicates_dropped, 1u);
}

TEST_F(NetBroker, AConcurrentWorkerHoldsSeveralRequestsAtOnceAndAnswersEachWhenDone) {
  start_broker();
  std::atomic<int> running{0}, most{0};
  WorkerOptions options{broker_->endpoint(), "wide", kFastHeartbeat, 20ms};
  options.concurrency = 4;
  workers_.push_back(std::make_unique<Worker>(context_, options, RequestHandler([&](std::string_view body) {
    const int now = ++running;
    for (int seen = most; now > seen && !most.compare_exchange_weak(seen, now);) {
    }
    std::this_thread::sleep_for(body == "slow" ? 600ms : 150ms);
    --running;
    return echo(body);
  })));
  Worker& worker = *workers_.back();
  worker_threads_.emplace_back([&worker] { worker.run(); });
  auto client = make_client();
  const RequestId slow = client.send("wide", "slow");
  std::map<RequestId, std::string> bodies;
  for (int i = 0; i < 6; ++i) bodies[client.send("wide", "n" + std::to_string(i))] = "n" + std::to_string(i);
  std::vector<RequestId> order;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (order.size() < 7 && std::chrono::steady_clock::now() < deadline)
    for (const auto& reply : client.poll(100ms)) {
      ASSERT_TRUE(reply.ok()) << reply.status.message();
      order.push_back(reply.id);
    }
  ASSERT_EQ(order.size(), 7u);
  EXPECT_EQ(most.load(), 4);
  EXPECT_EQ(order.back(), slow);  // the others did not wait for it
}

TEST_F(NetBroker, AStalledWorkersRequestsGoToAnotherWorker) {
  BrokerOptions options;
  options.stall_timeout = 1000ms;
  start_broker(options);
  // Outlives the test body: the stuck handler may still be running when it returns.
  auto release = std::make_shared<std::atomic<bool>>(false);
  WorkerOptions stuck{broker_->endpoint(), "work", kFastHeartbeat, 20ms};
  stuck.progress = [] { return std::uint64_t{42}; };  // never moves
  workers_.push_back(std::make_unique<Worker>(context_, stuck, RequestHandler([release](std::string_view body) {
    while (!*release) std::this_thread::sleep_for(10ms);
    return "stuck:" + std::string(body);
  })));
  Worker& first = *workers_.back();
  worker_threads_.emplace_back([&first] { first.run(); });
  auto client = make_client({2000ms, 2});
  const RequestId id = client.send("work", "x");
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (broker_->counters().requests_dispatched < 1 && std::chrono::steady_clock::now() < deadline) client.poll(10ms);
  start_worker("work", echo);
  auto probe = make_client();
  while (probe.request(std::string(mdp::kServiceCapacity), "work").body.rfind("2 ", 0) != 0 &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  std::vector<Reply> replies;
  while (replies.empty() && std::chrono::steady_clock::now() < deadline) replies = client.poll(100ms);
  *release = true;
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].id, id);
  EXPECT_EQ(replies[0].body, "echo:x");
  EXPECT_EQ(replies[0].attempts, 1);
  EXPECT_EQ(broker_->counters().workers_stalled, 1u);
  EXPECT_EQ(broker_->counters().requests_redelivered, 1u);
}

TEST_F(NetBroker, CapacityTellsWhatTheServicesWorkersTakeAtOnce) {
  BrokerOptions options;
  options.max_queued_requests = 100;
  start_broker(options);
  start_batch_worker("echo", recording_echo_ignored(), 16);
  auto client = make_client();
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  std::string answer;
  while (answer != "16 100" && std::chrono::steady_clock::now() < deadline)
    answer = client.request(std::string(mdp::kServiceCapacity), "echo").body;
  EXPECT_EQ(answer, "16 100");
  EXPECT_EQ(client.request(std::string(mdp::kServiceCapacity), "missing").body, "0 100");
}

TEST_F(NetBroker, ServiceDiscoveryTellsRegisteredFromUnknownServices) {
  start_broker();
  start_worker("echo", echo);
  auto client = make_client();
  // READY is asynchronous: "404" until the broker has it, then "200" for good.
  std::string answer;
  const auto deadline = std::chrono::steady_clock::now() + 3s;
  while ((answer = client.request(std::string(mdp::kServiceDiscovery), "echo").body) != "200" &&
         std::chrono::steady_clock::now() < deadline) {
    EXPECT_EQ(answer, "404");
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(answer, "200");
  EXPECT_EQ(client.request(std::string(mdp::kServiceDiscovery), "echo").body, "200");
  EXPECT_EQ(client.request(std::string(mdp::kServiceDiscovery), "missing").body, "404");
}

TEST_F(NetBroker, ClientRefusesABodyOverTheSizeLimitWithoutSendingIt) {
  start_broker();
  Client client(context_, ClientOptions{broker_->endpoint(), {500ms, 1}, 1024});
  auto reply = client.request("echo", std::string(2048, 'x'));
  EXPECT_EQ(reply.status.code(), travel::v1::STATUS_CODE_RESOURCE_EXHAUSTED);
  EXPECT_EQ(reply.attempts, 0);
}

TEST_F(NetBroker, StopReturnsFromRunPromptly) {
  start_broker();
  auto& worker = start_worker("echo", echo);
  auto started = std::chrono::steady_clock::now();
  worker.stop();
  worker_threads_.back().join();
  worker_threads_.pop_back();
  workers_.pop_back();
  broker_->stop();
  broker_thread_.join();
  EXPECT_LT(std::chrono::steady_clock::now() - started, 500ms);
}

// ---- batches (mdp.hpp: REQUESTS / REPLIES) ----

// Waits until `client` has every request's reply, checking each against "echo:<body>".
void expect_echoes(Client& client, const std::map<RequestId, std::string>& bodies) {
  std::size_t completed = 0;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (completed < bodies.size() && std::chrono::steady_clock::now() < deadline) {
    for (const auto& reply : client.poll(100ms)) {
      ASSERT_TRUE(reply.ok()) << reply.status.message();
      EXPECT_EQ(reply.body, "echo:" + bodies.at(reply.id));
      EXPECT_EQ(reply.attempts, 1);
      ++completed;
    }
  }
  EXPECT_EQ(completed, bodies.size());
}

BatchHandler recording_echo(std::mutex& mutex, std::vector<std::size_t>& batch_sizes) {
  return [&](const std::vector<std::string_view>& bodies) {
    {
      std::lock_guard lock(mutex);
      batch_sizes.push_back(bodies.size());
    }
    std::vector<HandlerOutcome> out;
    for (auto body : bodies) out.push_back({std::nullopt, echo(body)});
    return out;
  };
}

TEST_F(NetBroker, RequestsSentTogetherReachABatchWorkerTogetherAndEachReplyComesBackOnItsOwn) {
  start_broker();
  std::mutex mutex;
  std::vector<std::size_t> batches;
  start_batch_worker("echo", recording_echo(mutex, batches), 16);
  auto client = make_client();
  ASSERT_TRUE(client.request("echo", "warm-up").ok());
  std::map<RequestId, std::string> bodies;
  for (int i = 0; i < 40; ++i) bodies[client.send("echo", "n" + std::to_string(i))] = "n" + std::to_string(i);
  expect_echoes(client, bodies);
  std::lock_guard lock(mutex);
  // The 40 went out in one client message; the broker hands them over 16 at a time.
  EXPECT_EQ(batches, (std::vector<std::size_t>{1, 16, 16, 8}));
  EXPECT_EQ(broker_->counters().requests_received, 41u);
  EXPECT_EQ(broker_->counters().requests_dispatched, 41u);
  EXPECT_EQ(broker_->counters().replies_forwarded, 41u);
}

TEST_F(NetBroker, BrokerSplitsAQueueOverTheServicesWorkersInsteadOfGivingOneAllOfIt) {
  start_broker();
  std::mutex mutex;
  std::vector<std::size_t> batches;
  start_batch_worker("echo", recording_echo(mutex, batches), 1024);
  start_batch_worker("echo", recording_echo(mutex, batches), 1024);
  auto client = make_client();
  // Both registered: two requests sent together go one to each (a share of ceil(2 / 2) = 1).
  const auto registered_deadline = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < registered_deadline) {
    {
      std::lock_guard lock(mutex);
      batches.clear();
    }
    std::map<RequestId, std::string> pair{{client.send("echo", "a"), "a"}, {client.send("echo", "b"), "b"}};
    expect_echoes(client, pair);
    std::lock_guard lock(mutex);
    if (batches == std::vector<std::size_t>{1, 1}) break;
  }
  {
    std::lock_guard lock(mutex);
    ASSERT_EQ(batches, (std::vector<std::size_t>{1, 1})) << "the second worker never registered";
    batches.clear();
  }
  std::map<RequestId, std::string> bodies;
  for (int i = 0; i < 100; ++i) bodies[client.send("echo", "n" + std::to_string(i))] = "n" + std::to_string(i);
  expect_echoes(client, bodies);
  std::lock_guard lock(mutex);
  EXPECT_EQ(batches, (std::vector<std::size_t>{50, 50}));
}

TEST_F(NetBroker, AFailingRequestOfABatchFailsAloneAndTheOthersAreAnswered) {
  start_broker();
  start_batch_worker("picky",
                     RequestHandler([](std::string_view body) -> std::string {
                       if (body == "fail") throw ServiceError(travel::v1::STATUS_CODE_INVALID_ARGUMENT, "asked to fail");
                       if (body == "crash") throw std::runtime_error("boom");
                       return echo(body);
                     }),
                     16);
  auto client = make_client({5000ms, 1});
  std::map<RequestId, std::string> bodies;
  for (int i = 0; i < 6; ++i) bodies[client.send("picky", "n" + std::to_string(i))] = "n" + std::to_string(i);
  const RequestId failing = client.send("picky", "fail");
  const RequestId crashing = client.send("picky", "crash");
  std::size_t completed = 0;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (completed < 8 && std::chrono::steady_clock::now() < deadline) {
    for (const auto& reply : client.poll(100ms)) {
      ++completed;
      EXPECT_EQ(reply.attempts, 1);
      if (reply.id == failing) {
        EXPECT_EQ(reply.status.code(), travel::v1::STATUS_CODE_INVALID_ARGUMENT);
        EXPECT_EQ(reply.status.message(), "asked to fail");
      } else if (reply.id == crashing) {
        EXPECT_EQ(reply.status.code(), travel::v1::STATUS_CODE_INTERNAL);
        EXPECT_NE(reply.status.message().find("boom"), std::string::npos);
      } else {
        ASSERT_TRUE(reply.ok()) << reply.status.message();
        EXPECT_EQ(reply.body, echo(bodies.at(reply.id)));
      }
    }
  }
  EXPECT_EQ(completed, 8u);
  EXPECT_EQ(workers_.back()->counters().handler_failures, 2u);
}

TEST_F(NetBroker, MalformedBatchesAreCountedAndDropped) {
  start_broker();
  zmq::socket_t peer(context_, zmq::socket_type::dealer);
  peer.set(zmq::sockopt::linger, 0);
  peer.connect(broker_->endpoint());
  auto send = [&](std::vector<std::string> frames, std::uint8_t command, bool worker) {
    Frames message;
    message.push_back(make_frame(""));
    message.push_back(make_frame(worker ? mdp::kWorkerHeader : mdp::kClientHeader));
    message.push_back(make_command_frame(command));
    for (const auto& frame : frames) message.push_back(make_frame(frame));
    ASSERT_TRUE(try_send(peer, message));
  };
  send({"echo", "0", "id-without-body"}, static_cast<std::uint8_t>(mdp::ClientCommand::kRequests), false);
  send({"echo", "0"}, static_cast<std::uint8_t>(mdp::ClientCommand::kRequests), false);
  send({"client", "id", "body"}, static_cast<std::uint8_t>(mdp::WorkerCommand::kRequests), true);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (broker_->counters().malformed_messages < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  EXPECT_EQ(broker_->counters().malformed_messages, 3u);
  EXPECT_EQ(broker_->counters().requests_received, 0u);
}

TEST(NetShutdown, ContextShutdownEndsBrokerAndWorkerRuns) {
  zmq::context_t context;
  Broker broker(context, BrokerOptions{"tcp://127.0.0.1:*", kFastHeartbeat});
  Worker worker(context, WorkerOptions{broker.endpoint(), "echo", kFastHeartbeat}, echo);
  std::promise<void> broker_ended, worker_ended;
  std::thread broker_thread([&] { broker.run(); broker_ended.set_value(); });
  std::thread worker_thread([&] { worker.run(); worker_ended.set_value(); });
  // Both running, the worker registered: the shutdown ends real loops, not ones yet to start.
  Client client(context, ClientOptions{broker.endpoint(), {500ms, 1}});
  const auto deadline = std::chrono::steady_clock::now() + 3s;
  while (client.request(std::string(mdp::kServiceDiscovery), "echo").body != "200" &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(5ms);
  ASSERT_EQ(client.request("echo", "up").body, "echo:up");
  context.shutdown();
  const bool ended = broker_ended.get_future().wait_for(5s) == std::future_status::ready &&
                     worker_ended.get_future().wait_for(5s) == std::future_status::ready;
  if (!ended) {
    ADD_FAILURE() << "a run() did not return within 5 s of the context's shutdown";
    std::_Exit(1);  // the threads cannot be joined; ending here beats hanging until ctest's timeout
  }
  broker_thread.join();
  worker_thread.join();
}

}  // namespace
}  // namespace travel::net
