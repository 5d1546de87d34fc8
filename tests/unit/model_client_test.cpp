// The OpenAI-compatible client against a real local HTTP server: request shape, usage,
// malformed replies, 429 with Retry-After, 5xx then success, timeouts, refused connections
// and the concurrency limit.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "common/model_client/backoff.hpp"
#include "common/model_client/base64.hpp"
#include "common/model_client/model_errors.hpp"
#include "common/model_client/openai_client.hpp"
#include "tests/support/stand_in_model_server.hpp"

namespace travel::model {
namespace {

using testing::StandInModelServer;

ServerOptions fast_options(const std::string& base_url) {
  ServerOptions o;
  o.base_url = base_url;
  o.model = "stand-in-model";
  o.timeout_s = 2;
  o.retry.retries = 2;
  o.retry.backoff_initial_ms = 5;
  o.retry.backoff_max_ms = 20;
  return o;
}

Conversation hello() { return {{"user", {ContentPart::text("hello")}}}; }

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(ModelClient, SendsTextAndImagePartsWithTheKeyAndCountsUsage) {
  StandInModelServer server;
  server.on_chat([](const httplib::Request&, httplib::Response& r) {
    r.set_content(StandInModelServer::chat_reply("fine", 42, 7), "application/json");
  });
  ::setenv("TRAVEL_TEST_MODEL_KEY", "sk-secret-123", 1);
  ServerOptions options = fast_options(server.base_url());
  options.api_key_env = "TRAVEL_TEST_MODEL_KEY";
  options.temperature = 0.25;
  options.max_tokens = 64;
  OpenAiClient client(options, nullptr);
  const Conversation conversation{{"system", {ContentPart::text("be brief")}},
                                  {"user", {ContentPart::jpeg("\xff\xd8jpeg"), ContentPart::text("what is this?")}}};
  EXPECT_EQ(client.chat(conversation), "fine");

  const auto body = server.bodies().at(0);
  EXPECT_EQ(body["model"], "stand-in-model");
  EXPECT_DOUBLE_EQ(body["temperature"].get<double>(), 0.25);
  EXPECT_EQ(body["max_tokens"], 64);
  EXPECT_EQ(body["messages"][0]["role"], "system");
  const auto& parts = body["messages"][1]["content"];
  EXPECT_EQ(parts[0]["type"], "image_url");
  EXPECT_EQ(parts[0]["image_url"]["url"], "data:image/jpeg;base64," + base64_encode("\xff\xd8jpeg"));
  EXPECT_EQ(parts[1], (nlohmann::json{{"type", "text"}, {"text", "what is this?"}}));
  EXPECT_EQ(server.authorizations().at(0), "Bearer sk-secret-123");

  const auto counters = client.counters().snapshot();
  EXPECT_EQ(counters.calls, 1);
  EXPECT_EQ(counters.http_requests, 1);
  EXPECT_EQ(counters.prompt_tokens, 42);
  EXPECT_EQ(counters.completion_tokens, 7);
  ::unsetenv("TRAVEL_TEST_MODEL_KEY");
}

// Text alone is a plain string, which every OpenAI-compatible server takes; parts only with images.
TEST(ModelClient, TextOnlyMessagesSendTheirContentAsAPlainString) {
  OpenAiClient client(fast_options("http://127.0.0.1:9/v1"), nullptr);
  const auto body = client.chat_body({{"system", {ContentPart::text("You list landmarks.")}},
                                      {"user", {ContentPart::text("Instruction:"), ContentPart::text("walk on")}}});
  EXPECT_EQ(body["messages"][0]["content"], "You list landmarks.");
  EXPECT_EQ(body["messages"][1]["content"], "Instruction:\nwalk on");
}

// pricing: the reply's usage at USD per million tokens, counted with the call; a cache hit or a
// backend without pricing costs nothing.
TEST(ModelClient, TheTokensOfEachCallArePricedAsConfigured) {
  StandInModelServer server;
  server.on_chat([](const httplib::Request&, httplib::Response& r) {  // usage: 10 prompt, 3 completion tokens
    r.set_content(StandInModelServer::chat_reply("ok"), "application/json");
  });
  ServerOptions options = fast_options(server.base_url());
  options.input_per_mtok = 2.5;
  options.output_per_mtok = 10.0;
  OpenAiClient client(options, nullptr);
  client.chat(hello());
  client.chat(hello());
  EXPECT_EQ(client.counters().snapshot().cost_nano_usd, 2 * 55000);  // 2 x (10 x 2.5 + 3 x 10) / 1e6 USD
  EXPECT_NEAR(to_json(client.counters().snapshot())["cost_usd"].get<double>(), 110e-6, 1e-15);
  OpenAiClient unpriced(fast_options(server.base_url()), nullptr);
  unpriced.chat(hello());
  EXPECT_EQ(unpriced.counters().snapshot().cost_nano_usd, 0);
}

TEST(ModelClient, AnUnsetKeyVariableIsNamedNotGuessed) {
  ServerOptions options = fast_options("http://127.0.0.1:9/v1");
  options.api_key_env = "TRAVEL_TEST_NO_SUCH_KEY";
  try {
    OpenAiClient client(options, nullptr);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("TRAVEL_TEST_NO_SUCH_KEY"), std::string::npos);
  }
}

TEST(ModelClient, ABodyThatIsNotJsonIsAMalformedReplyAndNotRetried) {
  StandInModelServer server;
  server.on_chat([](const httplib::Request&, httplib::Response& r) { r.set_content("{\"choices\": [oops", "application/json"); });
  OpenAiClient client(fast_options(server.base_url()), nullptr);
  EXPECT_THROW(client.chat(hello()), MalformedReply);
  EXPECT_EQ(server.requests(), 1);
}

TEST(ModelClient, AReplyWithoutContentIsAMalformedReply) {
  StandInModelServer server;
  server.on_chat([](const httplib::Request&, httplib::Response& r) { r.set_content("{\"choices\": []}", "application/json"); });
  OpenAiClient client(fast_options(server.base_url()), nullptr);
  EXPECT_THROW(client.chat(hello()), MalformedReply);
}

TEST(ModelClient, Honours429RetryAfter) {
  StandInModelServer server;
  std::atomic<int> seen{0};
  server.on_chat([&](const httplib::Request&, httplib::Response& r) {
    if (seen++ == 0) {
      r.status = 429;
      r.set_header("Retry-After", "1");
      r.set_content("{\"error\": \"slow down\"}", "application/json");
      return;
    }
    r.set_content(StandInModelServer::chat_reply("ok"), "application/json");
  });
  OpenAiClient client(fast_options(server.base_url()), nullptr);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(client.chat(hello()), "ok");
  EXPECT_GE(seconds_since(start), 0.95);  // the backoff alone would have waited ~5 ms
  EXPECT_EQ(server.requests(), 2);
  EXPECT_EQ(client.counters().snapshot().retries, 1);
}

TEST(ModelClient, Retries500ThenSucceeds) {
  StandInModelServer server;
  std::atomic<int> seen{0};
  server.on_chat([&](const httplib::Request&, httplib::Response& r) {
    if (seen++ < 2) {
      r.status = 500;
      r.set_content("internal", "text/plain");
      return;
    }
    r.set_content(StandInModelServer::chat_reply("third time"), "application/json");
  });
  OpenAiClient client(fast_options(server.base_url()), nullptr);
  EXPECT_EQ(client.chat(hello()), "third time");
  const auto counters = client.counters().snapshot();
  EXPECT_EQ(counters.http_requests, 3);
  EXPECT_EQ(counters.retries, 2);
  EXPECT_EQ(counters.failures, 0);
}

TEST(ModelClient, GivesUpAfterItsRetriesAndNeverShowsTheKey) {
  StandInModelServer server;
  server.on_chat([](const httplib::Request&, httplib::Response& r) {
    r.status = 503;
    r.set_content("overloaded", "text/plain");
  });
  ::setenv("TRAVEL_TEST_MODEL_KEY", "sk-secret-456", 1);
  ServerOptions options = fast_options(server.base_url());
  options.api_key_env = "TRAVEL_TEST_MODEL_KEY";
  OpenAiClient client(options, nullptr);
  try {
    client.chat(hello());
    FAIL();
  } catch (const ServerError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("HTTP 503"), std::string::npos) << what;
    EXPECT_NE(what.find("3 attempts"), std::string::npos) << what;
    EXPECT_EQ(what.find("sk-secret-456"), std::string::npos) << what;
  }
  EXPECT_EQ(server.requests(), 3);
  EXPECT_EQ(client.counters().snapshot().failures, 1);
  ::unsetenv("TRAVEL_TEST_MODEL_KEY");
}

TEST(ModelClient, ClientErrorsAreNotRetried) {
  StandInModelServer server;
  server.on_chat([](const httplib::Request&, httplib::Response& r) {
    r.status = 400;
    r.set_content("{\"error\": \"unknown model\"}", "application/json");
  });
  OpenAiClient client(fast_options(server.base_url()), nullptr);
  try {
    client.chat(hello());
    FAIL();
  } catch (const ServerError& e) {
    EXPECT_NE(std::string(e.what()).find("HTTP 400: {\"error\": \"unknown model\"}"), std::string::npos) << e.what();
  }
  EXPECT_EQ(server.requests(), 1);
}

TEST(ModelClient, ATimeoutIsRetriedUntilTheServerHasBeenUnreachableTooLongThenReported) {
  StandInModelServer server;
  server.on_chat([](const httplib::Request&, httplib::Response& r) {
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    r.set_content(StandInModelServer::chat_reply("too late"), "application/json");
  });
  ServerOptions options = fast_options(server.base_url());
  options.timeout_s = 0.1;
  options.retry.retries = 0;  // counts HTTP errors only; an unreachable server has its own budget
  options.retry.unreachable_timeout_ms = 250;
  OpenAiClient client(options, nullptr);
  const auto start = std::chrono::steady_clock::now();
  try {
    client.chat(hello());
    FAIL();
  } catch (const ServerError& e) {
    EXPECT_NE(std::string(e.what()).find("Timeout"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unreachable_timeout_s"), std::string::npos) << e.what();
  }
  EXPECT_GE(seconds_since(start), 0.3);  // the first failure at 0.1 s, then 250 ms of outage
  EXPECT_LT(seconds_since(start), 1.0);
  EXPECT_GE(client.counters().snapshot().http_requests, 3);
}

TEST(ModelClient, OnceAServerHasBeenUnreachableTooLongEveryCallFailsAtOnce) {
  int port = 0;
  {
    StandInModelServer closed;  // bind a free port, then let it go
    port = closed.port();
  }
  ServerOptions options = fast_options("http://127.0.0.1:" + std::to_string(port) + "/v1");
  options.retry.unreachable_timeout_ms = 150;
  OpenAiClient client(options, nullptr);
  try {
    client.chat(hello());
    FAIL();
  } catch (const ServerError& e) {
    EXPECT_NE(std::string(e.what()).find("is unreachable"), std::string::npos) << e.what();
  }
  const int asked = client.counters().snapshot().http_requests;
  EXPECT_GT(asked, 3);  // past `retries`: refused connections are tried until the outage is too long
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(client.chat(hello()), ServerError);
  EXPECT_LT(seconds_since(start), 0.1);
  EXPECT_EQ(client.counters().snapshot().http_requests, asked + 1);
}

// A loopback port of the caller's own that refuses connections: bound, never listened on, so
// no other test can take it while it is "down"; close the descriptor to hand it on.
std::pair<int, int> refusing_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  const int yes = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) return {-1, 0};
  socklen_t size = sizeof address;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size);
  return {fd, ntohs(address.sin_port)};
}

TEST(ModelClient, AServerThatComesBackWithinTheUnreachableTimeoutAnswersTheWaitingCall) {
  const auto [reserved, port] = refusing_port();
  ASSERT_GE(reserved, 0);
  ServerOptions options = fast_options("http://127.0.0.1:" + std::to_string(port) + "/v1");
  options.retry.retries = 0;
  options.retry.backoff_max_ms = 50;
  options.retry.unreachable_timeout_ms = 5000;
  OpenAiClient client(options, nullptr);
  std::string answer;
  std::thread caller([&] { answer = client.chat(hello()); });
  // Refused three times meanwhile, then the server comes back on the same port.
  for (int i = 0; i < 400 && client.counters().snapshot().retries < 3; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_GE(client.counters().snapshot().retries, 3);
  ::close(reserved);
  StandInModelServer restarted(port);
  restarted.on_chat([](const httplib::Request&, httplib::Response& r) {
    r.set_content(StandInModelServer::chat_reply("back"), "application/json");
  });
  caller.join();
  EXPECT_EQ(answer, "back");
  EXPECT_GT(client.counters().snapshot().retries, 2);
  EXPECT_EQ(client.counters().snapshot().failures, 0);
}

TEST(ModelClient, ASlowServerSeesAtMostMaxConcurrencyRequests) {
  StandInModelServer server;
  server.on_chat([](const httplib::Request&, httplib::Response& r) {
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    r.set_content(StandInModelServer::chat_reply("done"), "application/json");
  });
  ServerOptions options = fast_options(server.base_url());
  options.max_concurrency = 2;
  OpenAiClient client(options, nullptr);
  std::vector<std::thread> callers;
  std::atomic<int> answered{0};
  for (int i = 0; i < 6; ++i)
    callers.emplace_back([&] {
      if (client.chat(hello()) == "done") ++answered;
    });
  for (auto& t : callers) t.join();
  EXPECT_EQ(answered, 6);
  EXPECT_EQ(server.requests(), 6);
  EXPECT_EQ(server.max_in_flight(), 2);
}

// Connections are kept between requests: 200 calls from 8 threads at max_concurrency 3 come on
// at most 3 connections (one per call in flight), and a retried 500 does not open a new one.
TEST(ModelClient, ConnectionsAreKeptOpenBetweenRequests) {
  StandInModelServer server;
  std::atomic<int> calls{0};
  server.on_chat([&](const httplib::Request&, httplib::Response& r) {
    if (++calls % 50 == 0) {
      r.status = 500;
      return;
    }
    r.set_content(StandInModelServer::chat_reply("done"), "application/json");
  });
  ServerOptions options = fast_options(server.base_url());
  options.max_concurrency = 3;
  OpenAiClient client(options, nullptr);
  std::vector<std::thread> callers;
  std::atomic<int> answered{0};
  for (int t = 0; t < 8; ++t)
    callers.emplace_back([&] {
      for (int i = 0; i < 25; ++i) answered += client.chat(hello()) == "done";
    });
  for (auto& t : callers) t.join();
  EXPECT_EQ(answered, 200);
  EXPECT_GT(server.requests(), 200);  // the retried ones
  EXPECT_LE(server.connections(), 3u) << server.requests() << " requests";
}

// One caller at a time: every call, the retried 500s included, comes on one connection.
TEST(ModelClient, OneCallerAtATimeUsesOneConnectionForAllItsRequests) {
  StandInModelServer server;
  std::atomic<int> calls{0};
  server.on_chat([&](const httplib::Request&, httplib::Response& r) {
    if (++calls % 10 == 0) {
      r.status = 500;
      return;
    }
    r.set_content(StandInModelServer::chat_reply("done"), "application/json");
  });
  OpenAiClient client(fast_options(server.base_url()), nullptr);
  int answered = 0;
  for (int i = 0; i < 30; ++i) answered += client.chat(hello()) == "done";
  EXPECT_EQ(answered, 30);
  EXPECT_EQ(server.requests(), 33);  // the 10th, 20th and 30th request were a 500, each retried
  EXPECT_EQ(server.connections(), 1u) << server.requests() << " requests";
}

TEST(ModelClient, EmbeddingsSendTheModalityField) {
  StandInModelServer server;
  server.on_embeddings([](const httplib::Request&, httplib::Response& r) {
    r.set_content(R"({"object":"list","data":[{"object":"embedding","index":0,"embedding":[0.5,-1,2]}],
                     "usage":{"prompt_tokens":4,"total_tokens":4}})",
                  "application/json");
  });
  ServerOptions options = fast_options(server.base_url());
  options.modality = "text";
  OpenAiClient client(options, nullptr);
  EXPECT_EQ(client.embed("a photo of a kitchen"), (std::vector<float>{0.5f, -1.f, 2.f}));
  const auto body = server.bodies().at(0);
  EXPECT_EQ(body["input"], nlohmann::json::array({"a photo of a kitchen"}));
  EXPECT_EQ(body["modality"], "text");
  EXPECT_EQ(client.counters().snapshot().prompt_tokens, 4);
}

TEST(ModelBackoff, RetryAfterSecondsAndDates) {
  EXPECT_EQ(parse_retry_after(" 3 "), std::chrono::milliseconds(3000));
  const auto now = std::chrono::system_clock::from_time_t(1445412480);  // 2015-10-21 07:28:00 UTC
  EXPECT_EQ(parse_retry_after("Wed, 21 Oct 2015 07:28:05 GMT", now), std::chrono::milliseconds(5000));
  EXPECT_EQ(parse_retry_after("Wed, 21 Oct 2015 07:27:00 GMT", now), std::chrono::milliseconds(0));
  EXPECT_FALSE(parse_retry_after("soon"));
  EXPECT_FALSE(parse_retry_after(""));
}

TEST(ModelBackoff, DoublesWithJitterUpToTheCap) {
  RetryPolicy policy;
  policy.backoff_initial_ms = 100;
  policy.backoff_max_ms = 350;
  policy.retry_after_max_ms = 2000;
  std::mt19937_64 rng(7);
  for (int i = 0; i < 50; ++i) {
    const auto first = backoff_delay(policy, 1, std::nullopt, rng).count();
    EXPECT_GE(first, 50);
    EXPECT_LE(first, 100);
    const auto third = backoff_delay(policy, 3, std::nullopt, rng).count();
    EXPECT_GE(third, 175);  // min(400, 350) * [0.5, 1]
    EXPECT_LE(third, 350);
  }
  EXPECT_EQ(backoff_delay(policy, 1, std::chrono::milliseconds(1500), rng).count(), 1500);
  EXPECT_EQ(backoff_delay(policy, 1, std::chrono::milliseconds(9000), rng).count(), 2000);
}

TEST(ModelBase64, EncodesWithPadding) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
}

}  // namespace
}  // namespace travel::model
