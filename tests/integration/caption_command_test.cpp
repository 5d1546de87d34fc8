// `travel caption` against a stand-in VLM server over the demo world with a tiny panorama per
// viewpoint: it asks 24 / crops_per_request requests per viewpoint, writes captions files a
// run reads without asking any model, and a second captioning sends nothing (the reply cache).
// A viewpoint whose image is missing or whose replies never parse is named, the others are
// captioned.
#include <gtest/gtest.h>

#include <atomic>
#include <regex>

#include <nlohmann/json.hpp>

#include "common/env/observations.hpp"
#include "tests/support/demo_panoramas.hpp"
#include "tests/support/service_processes.hpp"
#include "tests/support/stand_in_model_server.hpp"

namespace travel::testing {
namespace {

nlohmann::json read_json(const std::filesystem::path& file) { return nlohmann::json::parse(read_text_file(file.string())); }

// The images of the question (the first user message; a correction asked after it is text).
int images_in(const nlohmann::json& body) {
  int images = 0;
  for (const auto& message : body["messages"]) {
    if (message["role"] != "user") continue;
    for (const auto& part : message["content"]) images += part.value("type", "") == "image_url";
    break;
  }
  return images;
}

// The viewpoints of the demo world's val_seen scans (the ones captioned by default).
size_t demo_viewpoints(const std::filesystem::path& world) {
  std::set<std::string> scans;
  for (const auto& path : read_json(world / "r2r" / "R2R_val_seen.json")) scans.insert(path["scan"].get<std::string>());
  size_t count = 0;
  for (const auto& scan : scans)
    for (const auto& node : read_json(world / "mp3d" / "connectivity" / (scan + "_connectivity.json")))
      count += node.value("included", true);
  return count;
}

class CaptionCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    world = make_demo_world(dir);
    write_panoramas(world, dir.path() / "images");
    // A multi-image request gets a JSON array of one caption per image; a one-image request
    // free text over two lines; while prose_replies lasts, a request gets prose instead.
    server.on_chat([this](const httplib::Request& request, httplib::Response& response) {
      const auto body = nlohmann::json::parse(request.body);
      ++requests;
      const int images = images_in(body);
      std::string content;
      if (prose_replies > 0) {
        --prose_replies;
        content = "I see some rooms.";
      } else if (images == 1) {
        content = "a kitchen with a white counter and a sink\nIt looks clean.";
      } else {
        nlohmann::json captions = nlohmann::json::array();
        for (int i = 0; i < images; ++i) captions.push_back(i % 2 ? "a hallway with a wooden door" : "a kitchen with a sink");
        content = captions.dump();
      }
      response.set_content(StandInModelServer::chat_reply(content, 800, 60), "application/json");
    });
  }

  std::filesystem::path config(const std::string& extra = "") {
    const std::string yaml = "data_root: " + world.string() +
                             "\nbackends:\n  captioning: {kind: vlm, base_url: " + server.base_url() +
                             ", model: stand-in, cache: " + dir.file("replies.sqlite") +
                             ", retries: 0, image_root: " + (dir.path() / "images").string() +
                             ", crop_width: 32, pricing: {input_per_mtok: 2.5, output_per_mtok: 10}" + extra + "}\n";
    return dir.write("caption.yaml", yaml);
  }
  CliResult caption(const std::filesystem::path& config_file, const std::string& out) {
    return run_travel({"caption", "--config", config_file.string(), "--out", dir.file(out)}, dir.file(out + ".stderr"));
  }

  TempDir dir;
  std::filesystem::path world;
  StandInModelServer server;
  std::atomic<int> requests{0};
  std::atomic<int> prose_replies{0};
};

TEST_F(CaptionCommand, CaptionsEveryViewpointInThreeRequestsAndARunReadsThem) {
  const auto first = caption(config(), "overlay");
  ASSERT_EQ(first.status, 0) << first.output();
  const size_t viewpoints = demo_viewpoints(world);
  ASSERT_GT(viewpoints, 0u);
  EXPECT_EQ(requests.load(), static_cast<int>(3 * viewpoints));

  // The files are captions files: every viewpoint, 8 sectors x 3 rows, read by the loader.
  size_t captioned = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path() / "overlay" / "observations" / "captions")) {
    const auto store = ObservationStore::load(entry.path(), {});
    const auto captions = read_json(entry.path());
    captioned += captions.size();
    for (const auto& [viewpoint, text] : captions.items()) {
      const std::string t = text.get<std::string>();
      EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 32) << t;
      EXPECT_EQ(t.rfind("heading 0 - 45:\ndown: a kitchen with a sink\nmiddle: a kitchen with a sink\n", 0), 0u) << t;
      EXPECT_NE(t.find("heading 45 - 90:\ndown: a hallway with a wooden door\n"), std::string::npos) << t;
    }
  }
  EXPECT_EQ(captioned, viewpoints);
  const auto usage = read_json(dir.path() / "overlay" / "usage.json");
  EXPECT_EQ(usage["captioned"], viewpoints);
  EXPECT_EQ(usage["requests_per_viewpoint"], 3);
  EXPECT_EQ(usage["usage"]["calls"], 3 * viewpoints);
  EXPECT_NEAR(usage["usage"]["cost_usd"].get<double>(), 3 * viewpoints * (800 * 2.5 + 60 * 10) * 1e-6, 1e-9);

  // A second captioning asks nothing and writes the same files.
  const std::string before = read_text_file(dir.file("overlay/observations/captions/") +
                                            std::filesystem::directory_iterator(dir.path() / "overlay" / "observations" /
                                                                                "captions")->path().filename().string());
  requests = 0;
  const auto second = caption(config(), "again");
  ASSERT_EQ(second.status, 0) << second.output();
  EXPECT_EQ(requests.load(), 0);
  EXPECT_EQ(read_json(dir.path() / "again" / "usage.json")["usage"]["cache_hits"], 3 * viewpoints);
  EXPECT_EQ(read_text_file(dir.file("again/observations/captions/") +
                           std::filesystem::directory_iterator(dir.path() / "overlay" / "observations" / "captions")
                               ->path()
                               .filename()
                               .string()),
            before);

  // A run on the overlay: embedded backends, no model, every viewpoint's captions found; the
  // services read the overlay too (the same records), and it is what they read (a run on the
  // data root's own captions differs).
  TRAVEL_SKIP_WITHOUT_GLOVE();
  for (const std::string mode : {"in-process", "services"}) {
    const auto run = run_travel({"run", "--mode", mode, "--data", world.string(), "--observations", dir.file("overlay"),
                                 "--out", dir.file("run-" + mode)},
                                dir.file("run-" + mode + ".stderr"));
    ASSERT_EQ(run.status, 0) << run.output();
    const auto summary = read_json(dir.path() / ("run-" + mode) / "summary.json");
    EXPECT_EQ(summary["errors"], 0);
    EXPECT_TRUE(summary["observations_missing"].empty()) << summary["observations_missing"].dump();
  }
  EXPECT_EQ(requests.load(), 0);
  EXPECT_EQ(read_text_file(dir.file("run-in-process/episodes.jsonl")), read_text_file(dir.file("run-services/episodes.jsonl")));
  const auto own = run_travel({"run", "--data", world.string(), "--out", dir.file("run-own")}, dir.file("run-own.stderr"));
  ASSERT_EQ(own.status, 0) << own.output();
  EXPECT_NE(read_text_file(dir.file("run-own/episodes.jsonl")), read_text_file(dir.file("run-in-process/episodes.jsonl")));
}

TEST_F(CaptionCommand, EstimateAsksNothingAndCountsTheRequests) {
  const auto result = run_travel({"caption", "--config", config().string(), "--estimate"}, dir.file("estimate.stderr"));
  ASSERT_EQ(result.status, 0) << result.output();
  EXPECT_EQ(requests.load(), 0);
  std::smatch match;
  ASSERT_TRUE(std::regex_search(result.stdout, match, std::regex("\ncaptioning +([0-9]+) +([0-9]+) +([0-9]+) +([0-9.]+)")))
      << result.stdout;
  EXPECT_EQ(std::stoull(match[1]), 3 * demo_viewpoints(world));
  EXPECT_GT(std::stod(match[4]), 0.0);  // priced
}

TEST_F(CaptionCommand, OneCropPerRequestTakesFreeText) {
  const auto result = caption(config(", crops_per_request: 1"), "single");
  ASSERT_EQ(result.status, 0) << result.output();
  EXPECT_EQ(requests.load(), static_cast<int>(24 * demo_viewpoints(world)));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path() / "single" / "observations" / "captions")) {
    const auto captions = read_json(entry.path());
    for (const auto& [viewpoint, text] : captions.items())
      EXPECT_NE(text.get<std::string>().find("top: a kitchen with a white counter and a sink\nheading 45"),
                std::string::npos);
  }
}

TEST_F(CaptionCommand, ViewpointsThatCannotBeCaptionedAreNamedAndTheOthersWritten) {
  // One viewpoint without its image; the first two replies prose (the first viewpoint asked
  // fails after asking twice), the third too (the second viewpoint asked again once, then
  // captioned). One request at a time, so the order is the targets' order.
  std::vector<std::filesystem::path> images;
  for (const auto& scan : std::filesystem::directory_iterator(dir.path() / "images"))
    for (const auto& image : std::filesystem::directory_iterator(scan.path())) images.push_back(image.path());
  std::sort(images.begin(), images.end());
  ASSERT_GE(images.size(), 3u);
  std::filesystem::remove(images.back());
  const std::string missing = images.back().stem().string();
  prose_replies = 3;
  const auto result = caption(config(", crops_per_request: 24, max_concurrency: 1"), "partial");
  EXPECT_EQ(result.status, 1) << result.output();
  EXPECT_NE(result.output().find("viewpoint " + missing), std::string::npos) << result.output();
  EXPECT_NE(result.output().find("does not exist"), std::string::npos) << result.output();
  EXPECT_NE(result.output().find("two malformed replies"), std::string::npos) << result.output();
  const auto usage = read_json(dir.path() / "partial" / "usage.json");
  const size_t viewpoints = demo_viewpoints(world);
  EXPECT_EQ(usage["captioned"], viewpoints - 2);
  ASSERT_EQ(usage["failed"].size(), 2u);
  EXPECT_EQ(usage["usage"]["malformed_replies"], 3);
  EXPECT_EQ(requests.load(), static_cast<int>(viewpoints - 1 + 2));
  size_t written = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path() / "partial" / "observations" / "captions"))
    written += read_json(entry.path()).size();
  EXPECT_EQ(written, viewpoints - 2);
  bool named = false;
  for (const auto& f : usage["failed"]) named = named || f["viewpoint"] == missing;
  EXPECT_TRUE(named) << usage["failed"].dump();
}

}  // namespace
}  // namespace travel::testing
