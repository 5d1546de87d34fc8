// Every input the fuzzers (bench/fuzz) found a fault with, kept in tests/fuzz_regressions/<harness>/,
// goes through the same decoder again: it must succeed or fail with the documented exception
// whose message says what is wrong; never crash, hang or throw anything else. Where a harness's
// outcome per input is pinned (accepted, or refused with which words), an input that changes
// sides, or a kept input without a pin, fails.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "common/config/config.hpp"
#include "common/core/error.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/env/nav_graph.hpp"
#include "common/env/observations.hpp"
#include "common/model_client/json_reply.hpp"
#include "common/model_client/model_errors.hpp"
#include "common/model_client/openai_replies.hpp"
#include "common/net/service_error.hpp"
#include "common/services/evaluator.hpp"
#include "common/services/stage_handlers.hpp"
#include "common/backends/backend_factory.hpp"
#include "common/backends/llm_landmark_extractor.hpp"
#include "common/backends/vlm_grounder.hpp"
#include "common/backends/vlm_path_rater.hpp"
#include "tests/support/demo_stages.hpp"
#include "travel/v1/run.pb.h"

namespace travel {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressions = fs::path(TRAVEL_SOURCE_DIR) / "tests" / "fuzz_regressions";

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::vector<fs::path> inputs_of(const std::string& harness) {
  std::vector<fs::path> files;
  if (fs::is_directory(kRegressions / harness))
    for (const auto& entry : fs::directory_iterator(kRegressions / harness))
      if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Runs `decode` on every kept input of `harness`; an exception of type Expected is a clean
// error when its message is not empty; anything else fails the test naming the input.
template <typename Expected>
void expect_clean(const std::string& harness, const std::function<void(const std::string&)>& decode) {
  const auto files = inputs_of(harness);
  ASSERT_FALSE(files.empty()) << "no inputs in " << (kRegressions / harness);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    try {
      decode(read_bytes(file));
    } catch (const Expected& e) {
      EXPECT_STRNE(e.what(), "") << "an error without a message";
    } catch (const std::exception& e) {
      ADD_FAILURE() << "escaped as the wrong exception: " << e.what();
    }
  }
}

constexpr const char* kAccepted = "accepted";

// What `decode` did: "accepted", "refused: <message>" for an Expected, or "escaped: <message>".
template <typename Expected>
std::string outcome_of(const std::function<void()>& decode) {
  try {
    decode();
    return kAccepted;
  } catch (const Expected& e) {
    return std::string("refused: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("escaped: ") + e.what();
  }
}

// Checks one outcome against its pin: kAccepted, or words the refusal's message must hold.
void expect_pinned(const std::string& outcome, const std::string& pin) {
  if (pin == kAccepted) {
    EXPECT_EQ(outcome, kAccepted) << "pinned as accepted";
  } else {
    EXPECT_TRUE(outcome.starts_with("refused: ")) << "pinned as refused (" << pin << "), but " << outcome;
    EXPECT_NE(outcome.find(pin), std::string::npos) << "the refusal does not say '" << pin << "': " << outcome;
  }
}

// Every kept input of `harness` has a pin and meets it; every pin names a kept input.
template <typename Expected>
void expect_outcomes(const std::string& harness, const std::function<void(const std::string&)>& decode,
                     const std::map<std::string, std::string>& pins) {
  const auto files = inputs_of(harness);
  ASSERT_FALSE(files.empty()) << "no inputs in " << (kRegressions / harness);
  std::set<std::string> seen;
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const std::string name = file.filename().string();
    seen.insert(name);
    const std::string text = read_bytes(file);
    const auto outcome = outcome_of<Expected>([&] { decode(text); });
    const auto pin = pins.find(name);
    if (pin == pins.end()) {
      ADD_FAILURE() << "a kept input without a pinned outcome (it was " << outcome << ")";
      continue;
    }
    expect_pinned(outcome, pin->second);
  }
  for (const auto& [name, pin] : pins) EXPECT_TRUE(seen.contains(name)) << "pinned but not kept: " << harness << "/" << name;
}

}  // namespace

TEST(FuzzRegressions, EpisodeJson) {
  expect_clean<Error>("episode_json", [](const std::string& text) {
    (void)parse_r2r_episodes(text, "<regression>");
    (void)parse_r2r_paths(text, "<regression>");
  });
  // Not wrapped around to path 3.
  EXPECT_THROW(parse_r2r_episodes(read_bytes(kRegressions / "episode_json" / "path-id-wraps-to-3.json"), "<regression>"), Error);
}

TEST(FuzzRegressions, ObservationsJson) {
  // As fuzz_observations_json splits its input: captions JSON, NUL, objects JSON.
  expect_clean<Error>("observations_json", [](const std::string& input) {
    const auto nul = input.find('\0');
    std::optional<std::string_view> captions = std::string_view(input), objects;
    if (nul != std::string::npos) {
      captions = std::string_view(input).substr(0, nul);
      objects = std::string_view(input).substr(nul + 1);
      if (captions->empty()) captions.reset();
    }
    (void)ObservationStore::parse(captions, "<captions>", objects, "<objects>");
  });
  EXPECT_THROW(ObservationStore::parse(std::nullopt, "", R"({"v":[{"name":"bed","views":[4294967313]}]})", "<objects>"), Error);
}

TEST(FuzzRegressions, ConnectivityJson) {
  expect_outcomes<Error>(
      "connectivity_json", [](const std::string& text) { (void)NavGraph::parse_connectivity(text, "<regression>", "s"); },
      {{"number-overflow-1e400.json", "<regression>: malformed JSON"},
       {"number-overflow-negative-exponent.json", "<regression>: malformed JSON"},
       {"unobstructed-is-an-object.json", "field 'unobstructed' must be an array of one flag per viewpoint"}});
}

TEST(FuzzRegressions, ConfigYaml) {
  expect_outcomes<Error>(
      "config_yaml", [](const std::string& text) { (void)parse_config(text, "<regression>.yaml"); },
      {{"flow-mapping-with-list-key.yaml", "<regression>.yaml: '' has a key that is not a name"},
       {"method-with-list-key.yaml", "<regression>.yaml: 'method' has a key that is not a name"}});
}

// Each kept reply through each decoder of model replies, with the outcome of each pinned: the
// backends' parsers of bare chat content (which answer nullopt, never throw), then the HTTP body
// as a chat and as an embeddings answer.
TEST(FuzzRegressions, ModelReplies) {
  struct Pins {
    std::string chat, embedding;
  };
  const std::map<std::string, Pins> pins = {
      {"content-part-type-is-a-number.json", {kAccepted, "reply has no numeric data[0].embedding"}},
      {"message-is-a-string.json", {"reply has no choices[0].message object", "reply has no numeric data[0].embedding"}},
      {"rating-wraps-around-to-3.json", {"reply has no choices[0].message", "reply has no numeric data[0].embedding"}},
  };
  const auto files = inputs_of("model_replies");
  ASSERT_EQ(files.size(), pins.size()) << "every kept reply needs its pins here";
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const auto pin = pins.find(file.filename().string());
    ASSERT_NE(pin, pins.end()) << "a kept reply without pins";
    const std::string body = read_bytes(file);
    EXPECT_EQ(outcome_of<model::MalformedReply>([&] { (void)LlmLandmarkExtractor::parse_reply(body); }), kAccepted);
    EXPECT_EQ(outcome_of<model::MalformedReply>([&] { (void)VlmGrounder::parse_reply(body, 3); }), kAccepted);
    std::optional<double> rating;
    EXPECT_EQ(outcome_of<model::MalformedReply>([&] { rating = VlmPathRater::parse_reply(body); }),
              kAccepted);
    EXPECT_FALSE(rating.has_value()) << "none of the kept replies is a rating, yet it read " << *rating;
    nlohmann::json reply;
    ASSERT_EQ(outcome_of<model::MalformedReply>([&] { reply = model::parse_reply_body(body, "http://regression/v1"); }),
              kAccepted);
    expect_pinned(outcome_of<model::MalformedReply>(
                      [&] { (void)model::chat_reply_text(reply, "http://regression/v1/chat/completions"); }),
                  pin->second.chat);
    expect_pinned(outcome_of<model::MalformedReply>(
                      [&] { (void)model::embedding_reply_values(reply, "http://regression/v1/embeddings"); }),
                  pin->second.embedding);
  }
  // A rating the model did write as an integer is read as that integer.
  EXPECT_EQ(VlmPathRater::parse_reply(R"({"rating": 4})").value_or(-1), 4.0);
}

// The stage handlers and the evaluator on the demo world, as fuzz_service_requests drives them:
// the first byte picks landmarks, retrieval, paths, grounding, alignment or the evaluator.
TEST(FuzzRegressions, ServiceRequests) {
  if (const auto why = testing::demo_world_missing(); !why.empty()) GTEST_SKIP() << why;
  const testing::DemoStages stages;
  const auto& [config, world, backends, method] = stages;
  const std::vector<net::RequestHandler> handlers = {
      services::landmarks_handler(*backends.landmarks), services::retrieval_handler(world, *backends.retriever, *backends.rooms, backends.pointer.get()),
      services::paths_handler(world, method), services::grounding_handler(world, *backends.grounder),
      services::alignment_handler(method)};
  const fs::path reports = fs::temp_directory_path() / ("travel-fuzz-regressions-" + std::to_string(::getpid()));
  expect_clean<net::ServiceError>("service_requests", [&](const std::string& input) {
    ASSERT_FALSE(input.empty());
    std::string_view body = std::string_view(input).substr(1);
    const size_t pick = static_cast<uint8_t>(input[0]) % (handlers.size() + 1);
    if (pick < handlers.size()) {
      (void)handlers[pick](body);
      return;
    }
    services::Evaluator evaluator(world, method, reports / "journals");
    while (body.size() >= 2) {  // 2-byte little-endian length, then one EvaluatorMessage
      const size_t length = std::min<size_t>(static_cast<uint8_t>(body[0]) | static_cast<uint8_t>(body[1]) << 8, body.size() - 2);
      v1::EvaluatorMessage message;
      ASSERT_TRUE(message.ParseFromArray(body.data() + 2, static_cast<int>(length)));
      if (message.has_open_run()) message.mutable_open_run()->set_out_dir(reports.string());
      v1::EvaluatorReply reply;
      ASSERT_TRUE(reply.ParseFromString(evaluator.handle(message.SerializeAsString())));
      if (message.has_result()) {
        EXPECT_FALSE(reply.episode_error().empty()) << "a malformed result was evaluated";
      }
      body.remove_prefix(2 + length);
    }
  });
  fs::remove_all(reports);
}

}  // namespace travel
