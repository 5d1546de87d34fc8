// A failed episode is scored as the agent that never moved, on the full graph: worked by hand on
// five viewpoints one metre apart.
#include <gtest/gtest.h>

#include <cmath>

#include "common/pipeline/scoring.hpp"
#include "tests/support/line_world.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

class ScoreFailure : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.write("data/mp3d/connectivity/line_connectivity.json", testing::line_connectivity_json({"a", "b", "c", "d", "e"}));
  }
  static Episode episode(Path reference, std::string scan = "line") {
    Episode e;
    e.id = "7_0";
    e.scan = std::move(scan);
    e.reference = std::move(reference);
    return e;
  }
  static constexpr const char* kWhy = "grounding service failed: the model server is unreachable";
  testing::TempDir dir_;
};

TEST_F(ScoreFailure, EveryRepeatIsThePathOfTheStartAlone) {
  World world(DataRoot(dir_.path() / "data"), MapKind::kConnectivity);
  MethodOptions options;
  options.repeats = 3;
  const EpisodeResult result = failed_as_never_moved(world, options, episode({"a", "b", "c", "d", "e"}), kWhy);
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
  const EpisodeResult result = failed_as_never_moved(world, MethodOptions{}, episode({"a", "b"}, "missing"), kWhy);
  EXPECT_TRUE(result.repeat_metrics.empty());
  const EpisodeResult off_graph = failed_as_never_moved(world, MethodOptions{}, episode({"a", "z"}), kWhy);
  EXPECT_TRUE(off_graph.repeat_metrics.empty());
}

}  // namespace
}  // namespace travel
