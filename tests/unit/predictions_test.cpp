// The R2R results format: one point per viewpoint of the chosen path, each heading the direction
// of travel into it, worked by hand on viewpoints one metre apart along +x.
#include "common/eval/predictions.hpp"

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

TEST(Predictions, WrittenFromEpisodesJsonlWithAFailedEpisodeAtItsStart) {
  testing::TempDir dir;
  dir.write("data/mp3d/connectivity/line_connectivity.json", testing::line_connectivity_json({"a", "b", "c"}));
  World world(DataRoot(dir.path() / "data"), MapKind::kConnectivity);
  dir.write("out/episodes.jsonl",
            R"({"id": "1_0", "scan": "line", "heading": 0.5, "chosen": ["a", "b"], "reference": ["a", "b", "c"]})"
            "\n"
            R"({"id": "1_1", "scan": "gone", "heading": 2.0, "chosen": null, "reference": ["c", "b"]})"
            "\n");
  write_predictions(dir.path() / "out", world);
  const auto predictions = nlohmann::json::parse(testing::read_text_file(dir.file("out/predictions.json")));
  ASSERT_EQ(predictions.size(), 2u);
  EXPECT_EQ(predictions[0]["trajectory"].size(), 2u);
  EXPECT_EQ(predictions[1], (nlohmann::json{{"instr_id", "1_1"}, {"trajectory", {{"c", 2.0, 0.0}}}}));
  dir.write("out/episodes.jsonl", "{\"id\": \"2_0\", \"scan\": \"line\", \"chosen\": [\"a\", \"z\"], \"reference\": [\"a\"]}\n");
  try {
    write_predictions(dir.path() / "out", world);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("episodes.jsonl line 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace travel
