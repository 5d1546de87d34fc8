// A failed episode is scored as the agent that never moved, on the full graph: worked by hand on
// five viewpoints one metre apart.
#include <gtest/gtest.h>

#include <cmath>

#include "common/pipeline/stages.hpp"
#include "tests/support/line_world.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

class ScoreFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.write("data/mp3d/connectivity/line_connectivity.json", testing::line_connectivity_json({"a", "b", "c", "d", "e"}));
  }
  EpisodeResult failed(Path reference) const {
    Episode episode;
    episode.id = "7_0";
    episode.scan = "line";
    episode.reference = std::move(reference);
    return failed_result(episode, "grounding service failed: the model server is unreachable");
  }
  testing::TempDir dir_;
};

TEST_F(ScoreFailure, EveryRepeatIsThePathOfTheStartAlone) {
  World world(DataRoot(dir_.path() / "data"), MapKind::kConnectivity);
  MethodOptions options;
  options.repeats = 3;
  EpisodeResult result = failed({"a", "b", "c", "d", "e"});
  score_failure(world, options, result);
  EXPECT_FALSE(result.ok());  // the error stays
  ASSERT_EQ(result.repeat_metrics.size(), 3u);
  const auto& m = result.repeat_metrics[1];
  EXPECT_DOUBLE_EQ(m.ne, 4.0);  // d(a, e)
  EXPECT_FALSE(m.sr);
  EXPECT_FALSE(m.osr);
  EXPECT_DOUBLE_EQ(m.tl, 0.0);
  EXPECT_DOUBLE_EQ(m.spl, 0.0);
  EXPECT_DOUBLE_EQ(m.dtw, 10.0);                             // 0 + 1 + 2 + 3 + 4
  EXPECT_NEAR(m.ndtw, std::exp(-10.0 / (5 * 3.0)), 1e-12);   // exp(-DTW / (|R| x 3 m))
  EXPECT_DOUBLE_EQ(m.sdtw, 0.0);
  const double coverage = (1 + std::exp(-1 / 3.0) + std::exp(-2 / 3.0) + std::exp(-1.0) + std::exp(-4 / 3.0)) / 5;
  EXPECT_NEAR(m.cls, coverage / 2, 1e-12);                   // TL 0: coverage x PC with PC = 1/2
  EXPECT_FALSE(result.any_hypothesis_close);
  EXPECT_TRUE(result.reference_on_map);
}

TEST_F(ScoreFailure, AnEpisodeWhoseScanCannotBeReadStaysUnscored) {
  World world(DataRoot(dir_.path() / "data"), MapKind::kConnectivity);
  EpisodeResult result = failed({"a", "b"});
  result.episode.scan = "missing";
  score_failure(world, MethodOptions{}, result);
  EXPECT_TRUE(result.repeat_metrics.empty());
  EpisodeResult off_graph = failed({"a", "z"});
  score_failure(world, MethodOptions{}, off_graph);
  EXPECT_TRUE(off_graph.repeat_metrics.empty());
}

}  // namespace
}  // namespace travel
