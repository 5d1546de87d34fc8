// `travel run --mode services` (travel-launch, real processes over ipc://) against the
// in-process run of the same episodes and seed: the same episodes.jsonl, line for line, and
// the same metrics in summary.json.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/support/service_processes.hpp"

namespace travel::testing {
namespace {

nlohmann::json read_json(const std::filesystem::path& file) {
  return nlohmann::json::parse(read_text_file(file.string()));
}

void expect_same_report(const std::filesystem::path& in_process, const std::filesystem::path& services) {
  const auto a = read_lines(in_process / "episodes.jsonl");
  const auto b = read_lines(services / "episodes.jsonl");
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "episodes.jsonl line " << i + 1;
  const auto sa = read_json(in_process / "summary.json");
  const auto sb = read_json(services / "summary.json");
  for (const char* key : {"episodes", "errors", "repeats", "overall", "per_scan", "observations_missing",
                          "retrieval_precision_at_10"})
    EXPECT_EQ(sa.value(key, nlohmann::json()), sb.value(key, nlohmann::json())) << "summary.json '" << key << "'";
  EXPECT_EQ(sb.value("mode", ""), "services");
}

// The two runs' output, for what a test checks beyond their equality.
struct BothModes {
  CliResult in_process, services;
};

void compare_modes(const TempDir& dir, std::vector<std::string> selection, BothModes* runs = nullptr) {
  const std::string config = std::string(TRAVEL_SOURCE_DIR) + "/configs/local.yaml";
  std::vector<std::string> in_process{"run", "--config", config, "--out", dir.file("in-process")};
  in_process.insert(in_process.end(), selection.begin(), selection.end());
  const auto a = run_travel(in_process, dir.file("in-process.stderr"));
  ASSERT_EQ(a.status, 0) << a.stderr;

  std::vector<std::string> services{"run", "--mode", "services", "--config", config, "--out", dir.file("services")};
  services.insert(services.end(), selection.begin(), selection.end());
  const auto b = run_travel(services, dir.file("services.stderr"));
  ASSERT_EQ(b.status, 0) << b.stderr;
  EXPECT_NE(b.stdout.find(" episodes (0 errors)"), std::string::npos) << b.stdout;
  // travel-launch logged every process under the run's out dir and stopped them all.
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "services" / "logs" / "coordinator.log"));
  EXPECT_NE(read_text_file(dir.file("services/logs/launcher.log")).find("all processes stopped"), std::string::npos);
  expect_same_report(dir.path() / "in-process", dir.path() / "services");
  if (runs) *runs = {a, b};
}

TEST(ServicesEquivalence, DemoWorldMatchesInProcess) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  TempDir dir;
  const auto world = make_demo_world(dir);
  compare_modes(dir, {"--data", world.string()});
}

// REVERIE: the target travels to the evaluator, which scores it by the objects file; both modes
// write the same records, REVERIE's metrics and predictions.json with predObjId.
TEST(ServicesEquivalence, ReverieOnTheDemoWorldMatchesInProcess) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  TempDir dir;
  const auto world = make_demo_world(dir);
  compare_modes(dir, {"--data", world.string(), "--task", "reverie"});
  const auto summary = read_json(dir.path() / "services" / "summary.json");
  EXPECT_EQ(summary.value("task", ""), "reverie");
  EXPECT_EQ(summary["episodes"], 6);
  EXPECT_TRUE(summary["overall"].contains("rgs")) << summary["overall"].dump();
  EXPECT_TRUE(summary["overall"].contains("rgspl"));
  const auto predictions = read_json(dir.path() / "services" / "predictions.json");
  ASSERT_EQ(predictions.size(), 6u);
  EXPECT_EQ(predictions[0]["instr_id"], "201_60_0");
  EXPECT_EQ(predictions[2]["instr_id"], "201_62_0");
  for (const auto& p : predictions) EXPECT_TRUE(p["predObjId"].is_number_integer()) << p.dump();
  for (const auto& line : read_lines(dir.path() / "in-process" / "episodes.jsonl")) {
    const auto record = nlohmann::json::parse(line);
    EXPECT_EQ(record["task"], "reverie");
    EXPECT_TRUE(record["target_object"].is_number_integer());
    EXPECT_TRUE(record["metrics"].contains("rgs"));
  }
}

TEST(ServicesEquivalence, RealScanOfValSeenMatchesInProcess) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  const auto root = shared_data_root();
  if (root.empty()) GTEST_SKIP() << "no shared R2R data (../shared/data or $TRAVEL_DATA_ROOT)";
  TempDir dir;
  compare_modes(dir, {"--data", root.string(), "--split", "val_seen", "--scans", "8WUmhLawc2A"});
  EXPECT_EQ(read_lines(dir.path() / "services" / "episodes.jsonl").size(), 21u);
}

// A data root without the scan's captions and with one viewpoint's objects gone: both modes run
// it on what there is, and both say so in the log, summary.json, summary.md and the report.
TEST(ServicesEquivalence, ObservationsMissingAreSaidInBothModes) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  TempDir dir;
  const auto world = make_demo_world(dir);
  std::filesystem::remove(world / "observations" / "captions" / "demo_house.json");
  const auto objects_file = world / "observations" / "objects" / "demo_house.json";
  auto objects = read_json(objects_file);
  ASSERT_GT(objects.size(), 1u);
  objects.erase(objects.begin());
  std::ofstream(objects_file) << objects.dump();

  BothModes runs;
  compare_modes(dir, {"--data", world.string()}, &runs);
  const nlohmann::json expected = {{"demo_house", {"captions", "objects at 1 of 17 viewpoints"}}};
  const std::string said = "scan demo_house lacks captions and objects at 1 of 17 viewpoints";
  for (const char* mode : {"in-process", "services"}) {
    EXPECT_EQ(read_json(dir.path() / mode / "summary.json")["observations_missing"], expected) << mode;
    EXPECT_NE(read_text_file(dir.file(std::string(mode) + "/summary.md")).find(said), std::string::npos) << mode;
  }
  EXPECT_NE(runs.in_process.output().find(said), std::string::npos) << runs.in_process.output();
  EXPECT_NE(runs.services.output().find("observations missing: " + said), std::string::npos) << runs.services.output();
  EXPECT_NE(read_text_file(dir.file("services/logs/evaluator.log")).find(said), std::string::npos);

  const auto report = run_travel({"report", "--run", dir.file("services")}, dir.file("report.stderr"));
  ASSERT_EQ(report.status, 0) << report.output();
  EXPECT_NE(read_text_file(dir.file("services/report/index.html")).find("lacks captions, objects at 1 of 17 viewpoints"),
            std::string::npos);
}

}  // namespace
}  // namespace travel::testing
