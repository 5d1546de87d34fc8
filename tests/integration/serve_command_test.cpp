// `travel serve` answered through a real HTTP client (httplib's): each episode of the demo
// world gives the path `travel run` chose for it; every bad input is a 400 naming its field;
// 100 concurrent requests are all answered, each as in-process; the token and loopback rules.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/support/service_processes.hpp"

// After Eigen (through service_processes.hpp): a system header httplib pulls in defines `res`.
#include <httplib.h>

namespace travel::testing {
namespace {

struct Served {
  ChildProcess process;
  int port = 0;
};

Served serve(const TempDir& dir, std::vector<std::string> args, const std::string& name) {
  args.insert(args.begin(), {"serve", "--http", "127.0.0.1:0"});
  Served s{ChildProcess::spawn(bin_path("travel"), args, {dir.file(name + ".stderr")}), 0};
  for (int i = 0; i < 200 && s.port == 0; ++i) {
    const auto line = s.process.read_line(std::chrono::milliseconds(300));
    if (line && line->rfind("listening http://127.0.0.1:", 0) == 0) s.port = std::stoi(line->substr(27));
  }
  if (s.port == 0) throw std::runtime_error("travel serve did not listen: " + read_text_file(dir.file(name + ".stderr")));
  return s;
}

nlohmann::json body_of(const httplib::Result& result) { return nlohmann::json::parse(result->body); }

class ServeCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    TRAVEL_SKIP_WITHOUT_GLOVE();
    world = make_demo_world(dir);
    const auto run = run_travel({"run", "--data", world.string(), "--out", dir.file("run")}, dir.file("run.stderr"));
    ASSERT_EQ(run.status, 0) << run.output();
    for (const auto& line : read_lines(dir.path() / "run" / "episodes.jsonl")) episodes.push_back(nlohmann::json::parse(line));
  }
  static nlohmann::json request_of(const nlohmann::json& e) {
    return {{"scan", e["scan"]}, {"start", e["start"]}, {"heading", e["heading"]}, {"instruction", e["instruction"]},
            {"id", e["id"]}};
  }

  TempDir dir;
  std::filesystem::path world;
  std::vector<nlohmann::json> episodes;
};

TEST_F(ServeCommand, AnswersAsTheRunAndNamesTheFieldOfEveryBadInput) {
  auto served = serve(dir, {"--in-process", "--data", world.string()}, "serve");
  httplib::Client client("127.0.0.1", served.port);
  client.set_read_timeout(60, 0);

  const auto health = client.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  const auto scans = client.Get("/v1/scans");
  ASSERT_TRUE(scans);
  EXPECT_EQ(body_of(scans)["scans"][0]["scan"], "demo_house");
  EXPECT_GT(body_of(scans)["scans"][0]["viewpoints"].get<int>(), 0);

  const auto answer = client.Post("/v1/navigate", request_of(episodes[0]).dump(), "application/json");
  ASSERT_TRUE(answer);
  ASSERT_EQ(answer->status, 200) << answer->body;
  EXPECT_EQ(body_of(answer)["chosen"], episodes[0]["chosen"]);
  EXPECT_TRUE(body_of(answer)["metrics"].is_null());

  const auto expect_400 = [&](const std::string& body, const std::string& field, const std::string& words) {
    const auto r = client.Post("/v1/navigate", body, "application/json");
    ASSERT_TRUE(r) << body;
    EXPECT_EQ(r->status, 400) << body << " -> " << r->body;
    const auto j = nlohmann::json::parse(r->body);
    EXPECT_EQ(j["field"], field) << r->body;
    EXPECT_NE(j["error"].get<std::string>().find(words), std::string::npos) << r->body;
  };
  auto request = request_of(episodes[0]);
  expect_400("{not json", "body", "not JSON");
  expect_400("[1, 2]", "body", "JSON object");
  request["scan"] = "no-such-scan";
  expect_400(request.dump(), "scan", "no scan 'no-such-scan' under <data root>");
  {  // names the scan, never where the server's data lives
    const auto r = client.Post("/v1/navigate", request.dump(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->body.find(world.string()), std::string::npos) << r->body;
    EXPECT_EQ(r->body.find(dir.path().string()), std::string::npos) << r->body;
  }
  request = request_of(episodes[0]);
  request["start"] = "nowhere";
  expect_400(request.dump(), "start", "'nowhere' is not a viewpoint of scan demo_house");
  request = request_of(episodes[0]);
  request["instruction"] = "   ";
  expect_400(request.dump(), "instruction", "empty");
  request["instruction"] = std::string(5000, 'a');
  expect_400(request.dump(), "instruction", "longer than");
  request = request_of(episodes[0]);
  request.erase("start");
  expect_400(request.dump(), "start", "missing");
  request = request_of(episodes[0]);
  request["heading"] = "north";
  expect_400(request.dump(), "heading", "must be a number");
  // A body over the stated limit (64 KiB) is a 413 before it is read: this one is not JSON,
  // which a parse would have answered with a 400.
  for (const size_t size : {size_t{64 * 1024 + 1}, size_t{4 << 20}}) {
    const auto r = client.Post("/v1/navigate", std::string(size, '{'), "application/json");
    ASSERT_TRUE(r) << size;
    EXPECT_EQ(r->status, 413) << size << " -> " << r->body;
    EXPECT_EQ(nlohmann::json::parse(r->body)["error"], "the body is over 65536 bytes (--max-body-bytes)") << r->body;
  }
  expect_400(std::string(64 * 1024 - 3, ' ') + "[1]", "body", "JSON object");  // 64 KiB exactly: read and parsed
  // The server still answers after all of them.
  EXPECT_EQ(client.Get("/healthz")->status, 200);
  served.process.signal(SIGTERM);
  EXPECT_EQ(served.process.wait(std::chrono::seconds(10)), 0);
}

// A client that opens a connection, sends half a request and then nothing holds the only server
// thread for --read-timeout-s, not for ever: it is disconnected, and the next client is answered.
TEST_F(ServeCommand, ASlowClientIsDisconnectedAfterTheReadTimeoutAndFreesItsThread) {
  auto served = serve(dir, {"--in-process", "--data", world.string(), "--threads", "1", "--read-timeout-s", "1"}, "serve");
  const int slow = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(slow, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(served.port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(slow, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  const std::string half = "POST /v1/navigate HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 100\r\n";
  ASSERT_EQ(::send(slow, half.data(), half.size(), 0), static_cast<ssize_t>(half.size()));
  const auto sent = std::chrono::steady_clock::now();
  // Meanwhile another client asks; the one thread is the slow client's until it is dropped.
  std::optional<int> health;
  std::thread other([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // after the slow one has the thread
    httplib::Client client("127.0.0.1", served.port);
    client.set_read_timeout(30, 0);
    client.set_connection_timeout(30, 0);
    if (const auto r = client.Get("/healthz")) health = r->status;
  });
  char byte = 0;
  timeval limit{30, 0};
  ::setsockopt(slow, SOL_SOCKET, SO_RCVTIMEO, &limit, sizeof limit);
  const ssize_t got = ::recv(slow, &byte, 1, 0);  // 0 (closed) or the start of an error reply
  const auto held = std::chrono::steady_clock::now() - sent;
  ::close(slow);
  other.join();
  EXPECT_GE(got, 0) << "the server kept the half-sent request for 30 s";
  EXPECT_GE(held, std::chrono::milliseconds(900)) << "dropped before its read timeout";
  EXPECT_LT(held, std::chrono::seconds(10));
  EXPECT_EQ(health.value_or(-1), 200) << read_text_file(dir.file("serve.stderr"));
  served.process.signal(SIGTERM);
  EXPECT_EQ(served.process.wait(std::chrono::seconds(10)), 0);
}

TEST_F(ServeCommand, HundredConcurrentRequestsAreEachAnsweredAsInProcess) {
  auto served = serve(dir, {"--in-process", "--data", world.string()}, "serve");
  std::atomic<int> answered{0}, same{0};
  std::mutex mutex;
  std::vector<std::string> problems;
  std::vector<std::thread> clients;
  for (int c = 0; c < 100; ++c)
    clients.emplace_back([&, c] {
      const auto& e = episodes[static_cast<size_t>(c) % episodes.size()];
      httplib::Client client("127.0.0.1", served.port);
      client.set_read_timeout(120, 0);
      const auto r = client.Post("/v1/navigate", request_of(e).dump(), "application/json");
      if (!r || r->status != 200) {
        std::lock_guard lock(mutex);
        problems.push_back(r ? std::to_string(r->status) + " " + r->body : httplib::to_string(r.error()));
        return;
      }
      ++answered;
      same += nlohmann::json::parse(r->body)["chosen"] == e["chosen"];
    });
  for (auto& t : clients) t.join();
  EXPECT_EQ(answered.load(), 100) << (problems.empty() ? "" : problems.front()) << read_text_file(dir.file("serve.stderr"));
  EXPECT_EQ(same.load(), 100);
  served.process.signal(SIGTERM);
  served.process.wait(std::chrono::seconds(10));
}

TEST_F(ServeCommand, InFrontOfRunningServicesAnswersAsInProcess) {
  ServicesSetup setup;
  setup.data_root = world;
  const auto config = write_services_config(dir, setup);
  auto services = launch_services(dir, config);
  auto served = serve(dir, {"--coordinator", services.coordinator, "--config", config.string()}, "serve-services");
  httplib::Client client("127.0.0.1", served.port);
  client.set_read_timeout(60, 0);
  for (size_t i = 0; i < 3 && i < episodes.size(); ++i) {
    const auto r = client.Post("/v1/navigate", request_of(episodes[i]).dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(nlohmann::json::parse(r->body)["chosen"], episodes[i]["chosen"]) << i;
  }
  served.process.signal(SIGTERM);
  served.process.wait(std::chrono::seconds(10));
  services.stop();
}

TEST_F(ServeCommand, TokenAndLoopbackRules) {
  const auto remote = run_travel({"serve", "--http", "0.0.0.0:0", "--in-process", "--data", world.string()},
                                 dir.file("remote.stderr"));
  EXPECT_EQ(remote.status, 2);
  EXPECT_NE(remote.output().find("not loopback: pass --allow-remote and --token-file"), std::string::npos)
      << remote.output();
  const auto port = run_travel({"serve", "--http", "127.0.0.1:http", "--in-process", "--data", world.string()},
                               dir.file("port.stderr"));
  EXPECT_EQ(port.status, 2);
  EXPECT_NE(port.output().find("the port must be a number 0-65535"), std::string::npos) << port.output();
  const auto token = dir.write("token", "0123456789abcdef-token\n");
  auto served = serve(dir, {"--in-process", "--data", world.string(), "--token-file", token.string()}, "token");
  httplib::Client client("127.0.0.1", served.port);
  EXPECT_EQ(client.Get("/healthz")->status, 401);
  EXPECT_EQ(client.Get("/healthz", {{"Authorization", "Bearer 0123456789abcdef-token"}})->status, 200);
  served.process.signal(SIGTERM);
  served.process.wait(std::chrono::seconds(10));
}

}  // namespace
}  // namespace travel::testing
