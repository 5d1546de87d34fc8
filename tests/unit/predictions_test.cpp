// The R2R results format: one point per viewpoint of the chosen path, each heading the direction
// of travel into it, worked by hand on viewpoints one metre apart along +x; and the run's files.
#include "common/eval/predictions.hpp"
#include "common/eval/run_files.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "common/core/error.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/line_world.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

TEST(Predictions, EachPointFacesTheWayItWasReachedAndTheStartKeepsTheEpisodesHeading) {
  testing::TempDir dir;
  dir.write("data/mp3d/connectivity/line_connectivity.json", testing::line_connectivity_json({"a", "b", "c"}));
  World world(DataRoot(dir.path() / "data"), MapKind::kConnectivity);
  const NavGraph& g = world.scene("line")->full_graph();
  const auto there = prediction_of(g, "12_0", {"a", "b", "c"}, 1.25);
  EXPECT_EQ(there["instr_id"], "12_0");
  ASSERT_EQ(there["trajectory"].size(), 3u);
  EXPECT_EQ(there["trajectory"][0], nlohmann::json::array({"a", 1.25, 0.0}));
  EXPECT_NEAR(there["trajectory"][1][1].get<double>(), std::numbers::pi / 2, 1e-12);  // towards +x
  EXPECT_NEAR(there["trajectory"][2][1].get<double>(), std::numbers::pi / 2, 1e-12);
  const auto back = prediction_of(g, "12_1", {"c", "b"}, 0.0);
  EXPECT_NEAR(back["trajectory"][1][1].get<double>(), 3 * std::numbers::pi / 2, 1e-12);  // towards -x, in [0, 2 pi)
  EXPECT_EQ(back["trajectory"][1][2], 0.0);
}

TEST(Predictions, MadeFromRecordsWithAFailedEpisodeAtItsStart) {
  testing::TempDir dir;
  dir.write("data/mp3d/connectivity/line_connectivity.json", testing::line_connectivity_json({"a", "b", "c"}));
  World world(DataRoot(dir.path() / "data"), MapKind::kConnectivity);
  const auto there = prediction_of_record(world, nlohmann::json::parse(
      R"({"id": "1_0", "scan": "line", "heading": 0.5, "chosen": ["a", "b"], "reference": ["a", "b", "c"]})"));
  EXPECT_EQ(there["trajectory"].size(), 2u);
  const auto failed = prediction_of_record(world, nlohmann::json::parse(
      R"({"id": "1_1", "scan": "gone", "heading": 2.0, "chosen": null, "reference": ["c", "b"]})"));
  EXPECT_EQ(failed, (nlohmann::json{{"instr_id", "1_1"}, {"trajectory", {{"c", 2.0, 0.0}}}}));
  const auto reverie = prediction_of_record(world, nlohmann::json::parse(
      R"({"id": "2_5_0", "scan": "line", "task": "reverie", "chosen": ["a"], "reference": ["a"], "pointed_object": 17})"));
  EXPECT_EQ(reverie["predObjId"], 17);
  EXPECT_THROW(prediction_of_record(world, nlohmann::json::parse(
                   R"({"id": "2_0", "scan": "line", "chosen": ["a", "z"], "reference": ["a"]})")),
               std::exception);
}

// The run's files: records in any order come out in sequence order, repeats ignored, each
// file whole only when finished, even past a gap.
TEST(RunFiles, WritesRecordsInSequenceOrderOnlyWholeWhenFinished) {
  testing::TempDir dir;
  {
    RunFiles files(dir.path() / "out");
    files.add({2, "c", "", R"({"id":"c"})", R"({"instr_id":"c"})"});
    files.add({0, "a", "", R"({"id":"a"})", R"({"instr_id":"a"})"});
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "out" / "episodes.jsonl"));
    files.add({1, "b", "boom", R"({"id":"b"})", R"({"instr_id":"b"})"});
    files.add({0, "a", "", R"({"id":"again"})", R"({"instr_id":"again"})"});
    EXPECT_EQ(files.added(), 3u);
    files.finish({{"episodes", 3}}, "# summary\n");
  }
  EXPECT_EQ(testing::read_text_file(dir.file("out/episodes.jsonl")), "{\"id\":\"a\"}\n{\"id\":\"b\"}\n{\"id\":\"c\"}\n");
  EXPECT_EQ(testing::read_text_file(dir.file("out/predictions.json")),
            "[\n {\"instr_id\":\"a\"},\n {\"instr_id\":\"b\"},\n {\"instr_id\":\"c\"}\n]\n");
  EXPECT_EQ(nlohmann::json::parse(testing::read_text_file(dir.file("out/summary.json")))["episodes"], 3);
  EXPECT_EQ(testing::read_text_file(dir.file("out/summary.md")), "# summary\n");
  RunFiles gap(dir.path() / "gap");
  gap.add({3, "d", "", R"({"id":"d"})", R"({"instr_id":"d"})"});
  gap.add({1, "b", "", R"({"id":"b"})", R"({"instr_id":"b"})"});
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "gap" / "episodes.jsonl"));
  gap.finish(nlohmann::json::object(), "");
  EXPECT_EQ(testing::read_text_file(dir.file("gap/episodes.jsonl")), "{\"id\":\"b\"}\n{\"id\":\"d\"}\n");
  EXPECT_EQ(nlohmann::json::parse(testing::read_text_file(dir.file("gap/predictions.json"))).size(), 2u);
}

}  // namespace
}  // namespace travel
