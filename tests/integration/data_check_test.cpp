// `travel data check` on the demo world and on broken copies of it: one line per part, where a
// missing part comes from, the file at fault, and exit 0 only when a run would find everything.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/support/service_processes.hpp"

namespace travel::testing {
namespace {

class DataCheck : public ::testing::Test {
 protected:
  void SetUp() override { world_ = make_demo_world(dir_); }
  CliResult check(const std::filesystem::path& root, const std::string& split = "val_seen") {
    return run_travel({"data", "check", "--data", root.string(), "--split", split}, dir_.file("check.stderr"));
  }
  // The line of one part, e.g. "missing   captions      for 1 scan: demo_house".
  static std::string line_of(const CliResult& result, const std::string& part) {
    std::istringstream in(result.stdout);
    for (std::string line; std::getline(in, line);)
      if (line.size() > 10 && line.compare(10, part.size() + 1, part + " ") == 0) return line;
    return "";
  }

  TempDir dir_;
  std::filesystem::path world_;
};

TEST_F(DataCheck, TheDemoWorldHasEveryPart) {
  const auto result = check(world_);
  ASSERT_EQ(result.status, 0) << result.output();
  EXPECT_EQ(line_of(result, "episodes"), "found     episodes      r2r/R2R_val_seen.json: 5 paths, 15 episodes, 1 scan");
  EXPECT_EQ(line_of(result, "connectivity"), "found     connectivity  1 scan, 17 viewpoints");
  EXPECT_EQ(line_of(result, "captions"), "found     captions      1 scan, 17 viewpoints with captions");
  EXPECT_EQ(line_of(result, "objects"), "found     objects       1 scan, 17 viewpoints with objects");
}

TEST_F(DataCheck, ReverieReadsItsOwnSplitFileAndStillR2rTrain) {
  const auto result =
      run_travel({"data", "check", "--data", world_.string(), "--task", "reverie"}, dir_.file("check.stderr"));
  ASSERT_EQ(result.status, 0) << result.output();
  EXPECT_EQ(line_of(result, "episodes"),
            "found     episodes      reverie/REVERIE_val_seen.json: 4 paths, 6 episodes, 1 scan");
  EXPECT_EQ(line_of(result, "train paths"), "found     train paths   r2r/R2R_train.json: 5 paths, 5 episodes, 1 scan");
  std::filesystem::remove(world_ / "reverie" / "REVERIE_val_seen.json");
  const auto missing =
      run_travel({"data", "check", "--data", world_.string(), "--task", "reverie"}, dir_.file("check.stderr"));
  EXPECT_EQ(missing.status, 1) << missing.output();
  EXPECT_EQ(line_of(missing, "episodes"), "missing   episodes      reverie/REVERIE_val_seen.json");
  EXPECT_NE(missing.stdout.find("github.com/YuankaiQi/REVERIE"), std::string::npos) << missing.stdout;
}

TEST_F(DataCheck, AMissingCaptionsFileSaysWhereTheOriginalLives) {
  std::filesystem::remove(world_ / "observations" / "captions" / "demo_house.json");
  const auto result = check(world_);
  EXPECT_EQ(result.status, 1) << result.output();
  EXPECT_EQ(line_of(result, "captions"), "missing   captions      for 1 scan: demo_house");
  EXPECT_NE(result.stdout.find("get it: NavGPT's BLIP-2 observations"), std::string::npos) << result.stdout;
  EXPECT_NE(result.stdout.find("DATA/observations/captions/<scan>.json"), std::string::npos) << result.stdout;
  EXPECT_EQ(line_of(result, "objects"), "found     objects       1 scan, 17 viewpoints with objects");
}

TEST_F(DataCheck, ViewpointsMissingFromTheObjectsAreCounted) {
  const auto file = world_ / "observations" / "objects" / "demo_house.json";
  auto objects = nlohmann::json::parse(read_text_file(file.string()));
  objects.erase(objects.begin());
  objects.erase(objects.begin());
  std::ofstream(file) << objects.dump();
  const auto result = check(world_);
  EXPECT_EQ(result.status, 1) << result.output();
  EXPECT_EQ(line_of(result, "objects"), "missing   objects       at 2 of 17 viewpoints, in 1 scan: demo_house");
  EXPECT_NE(result.stdout.find("travel data import-reverie --bbox-dir BBox --out DATA/observations/objects"),
            std::string::npos);
}

TEST_F(DataCheck, AMalformedFileIsNamed) {
  const auto objects = world_ / "observations" / "objects" / "demo_house.json";
  std::ofstream(objects) << "{\"a\": [{\"id\": 1}]}";
  std::ofstream(world_ / "observations" / "captions" / "demo_house.json") << "{\"v\": ";
  const auto result = check(world_);
  EXPECT_EQ(result.status, 1) << result.output();
  const auto objects_line = line_of(result, "objects");
  EXPECT_EQ(objects_line.rfind("malformed objects       in 1 scan (demo_house); first: " + objects.string(), 0), 0u)
      << objects_line;
  EXPECT_EQ(line_of(result, "captions").rfind("malformed captions", 0), 0u) << result.stdout;
  EXPECT_NE(line_of(result, "captions").find("demo_house.json"), std::string::npos) << result.stdout;
}

TEST_F(DataCheck, MissingConnectivityAndEpisodesAreSaid) {
  std::filesystem::remove(world_ / "mp3d" / "connectivity" / "demo_house_connectivity.json");
  auto result = check(world_);
  EXPECT_EQ(result.status, 1) << result.output();
  EXPECT_EQ(line_of(result, "connectivity"), "missing   connectivity  for 1 scan: demo_house");
  EXPECT_NE(result.stdout.find("get it: Matterport3DSimulator's connectivity/"), std::string::npos);

  result = check(world_, "val_unseen");
  EXPECT_EQ(result.status, 1) << result.output();
  EXPECT_EQ(line_of(result, "episodes"), "missing   episodes      r2r/R2R_val_unseen.json");
  EXPECT_NE(result.stdout.find("get it: Room-to-Room"), std::string::npos);
}

TEST_F(DataCheck, TheSharedDataRootIsCompleteForValSeen) {
  const auto root = shared_data_root();
  if (root.empty()) GTEST_SKIP() << "no shared R2R data (../shared/data or $TRAVEL_DATA_ROOT)";
  const auto result = check(root);
  ASSERT_EQ(result.status, 0) << result.output();
  EXPECT_EQ(line_of(result, "captions"), "found     captions      56 scans, 7477 viewpoints with captions");
}

}  // namespace
}  // namespace travel::testing
