// The report's parts: HTML escaping, floors from heights, where landmarks were grounded, the
// episode plot's panels and colours, and episodes.jsonl errors that name the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-enum-enum-conversion"
#include <opencv2/imgcodecs.hpp>
#pragma GCC diagnostic pop

#include "common/core/error.hpp"
#include "common/report/bev_plot.hpp"
#include "common/report/html_escape.hpp"
#include "common/report/html_report.hpp"
#include "common/report/run_report.hpp"

namespace travel::report {
namespace {

// Two floors 3 m apart joined by a stair step halfway: a0-a1-a2 below, s between, b0-b1 above.
NavGraph two_floor_house() {
  return NavGraph("house", {"a0", "a1", "a2", "s", "b0", "b1"},
                  {{0, 0, 1.5}, {2, 0, 1.5}, {4, 0, 1.5}, {4, 1, 3.0}, {4, 2, 4.5}, {2, 2, 4.5}},
                  {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}});
}

int count_colour(const cv::Mat& image, const cv::Scalar& colour) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const auto p = image.at<cv::Vec3b>(y, x);
      n += p[0] == colour[0] && p[1] == colour[1] && p[2] == colour[2];
    }
  return n;
}

TEST(HtmlEscape, EscapesMarkupAndReplacesInvalidUtf8) {
  EXPECT_EQ(html_escape("<a href='x'>&\"</a>"), "&lt;a href=&#39;x&#39;&gt;&amp;&quot;&lt;/a&gt;");
  EXPECT_EQ(html_escape("caf\xC3\xA9"), "caf\xC3\xA9");
  EXPECT_EQ(html_escape("bad \xFF byte"), "bad \xEF\xBF\xBD byte");
  EXPECT_EQ(html_escape("cut \xE2\x82"), "cut \xEF\xBF\xBD\xEF\xBF\xBD");
}

TEST(FloorLevels, HeightsClusterIntoFloorsAndStairsJoinTheNearest) {
  const auto graph = two_floor_house();
  const auto levels = find_floor_levels(graph);
  ASSERT_EQ(levels.heights.size(), 2u);
  EXPECT_NEAR(levels.heights[0], 1.5, 1e-9);
  EXPECT_NEAR(levels.heights[1], 4.5, 1e-9);
  EXPECT_EQ(levels.floor_of, (std::vector<int>{0, 0, 0, 0, 1, 1}));  // the step at 3.0 m: a tie, the lower floor
}

EpisodeRecord episode_up_the_stairs() {
  EpisodeRecord e;
  e.id = "7_0";
  e.scan = "house";
  e.landmarks = {"hallway", "office"};
  e.reference = {"a0", "a1", "a2", "s", "b0", "b1"};
  e.hypotheses = {{"a0", "a1", "a2"}, {"a0", "a1", "a2", "s", "b0"}};
  e.grounding = {{{1, 0, 0}, {0, 0, 0}}, {{0.2, 0.9, 0.9, 0, 0}, {0, 0, 0, 0, 0.7}}};
  e.chosen = 1;
  e.chosen_path = e.hypotheses[1];
  e.ndtw = 0.8;
  e.sr = 1;
  return e;
}

TEST(BevPlot, LandmarksAreGroundedWhereTheChosenHypothesisScoresThemBest) {
  const auto nodes = grounded_nodes(episode_up_the_stairs());
  ASSERT_EQ(nodes.size(), 2u);
  EXPECT_EQ(nodes[0], (std::vector<ViewpointId>{"a1", "a2"}));  // a tie: both
  EXPECT_EQ(nodes[1], (std::vector<ViewpointId>{"b0"}));
  auto none = episode_up_the_stairs();
  none.chosen = -1;
  EXPECT_TRUE(grounded_nodes(none)[0].empty());
}

TEST(BevPlot, OnePanelPerFloorTouchedWithTheReferenceAndChosenPathsDrawn) {
  const auto graph = two_floor_house();
  const auto levels = find_floor_levels(graph);
  const auto both = plot_episode(episode_up_the_stairs(), graph, levels);
  // Downstairs only: the chosen path a0-a1-a2 (4 m), and a reference of `reference`.
  auto downstairs = [&](Path reference) {
    auto e = episode_up_the_stairs();
    e.reference = std::move(reference);
    e.hypotheses = {{"a0", "a1", "a2"}};
    e.grounding = {{{1, 0, 0}, {0, 0, 0}}};
    e.chosen = 0;
    e.chosen_path = e.hypotheses[0];
    return plot_episode(e, graph, levels);
  };
  const auto one = downstairs({"a0", "a1"});
  EXPECT_GT(both.image().cols, one.image().cols);  // a second panel
  EXPECT_EQ(both.image().rows, one.image().rows);
  // The pixels each path adds over the same plot without it (the legend has its swatches): the
  // reference of 4 m adds about twice what the reference of 2 m adds, and the chosen path's
  // colour is on the map, not only in the legend.
  const int legend_only = count_colour(downstairs({}).image(), colours::kReference);
  const int two_metres = count_colour(one.image(), colours::kReference) - legend_only;
  const int four_metres = count_colour(downstairs({"a0", "a1", "a2"}).image(), colours::kReference) - legend_only;
  EXPECT_GT(two_metres, 200) << "the 2 m reference is not drawn";
  EXPECT_GT(four_metres, 1.5 * two_metres) << two_metres << " pixels for 2 m";
  EXPECT_LT(four_metres, 2.5 * two_metres) << two_metres << " pixels for 2 m";
  auto unchosen = episode_up_the_stairs();
  unchosen.chosen = -1;
  unchosen.chosen_path = {};
  EXPECT_GT(count_colour(both.image(), colours::kChosen), count_colour(plot_episode(unchosen, graph, levels).image(), colours::kChosen) + 200)
      << "the chosen path is not drawn";
  // The PNG holds the plot, pixel for pixel.
  const auto file = std::filesystem::temp_directory_path() / "travel_report_test_plot.png";
  both.write_png(file.string());
  const cv::Mat read_back = cv::imread(file.string(), cv::IMREAD_COLOR);
  ASSERT_EQ(read_back.size(), both.image().size());
  ASSERT_EQ(read_back.type(), both.image().type());
  cv::Mat difference;
  cv::absdiff(read_back, both.image(), difference);
  EXPECT_EQ(cv::norm(difference, cv::NORM_INF), 0.0) << "the PNG is not the plot";
  std::filesystem::remove(file);
  EXPECT_THROW(both.write_png("/nonexistent-dir/plot.png"), Error);
}

TEST(HtmlReport, RowsCarryFilterableDataAndEscapedText) {
  HtmlReportInput input;
  input.run = "out/<run>";
  input.summary = {{"episodes", 1}, {"errors", 0}, {"per_scan", {{"house", {{"ndtw", 0.5}}}}}, {"overall", {{"ndtw", 0.5}}}};
  auto e = episode_up_the_stairs();
  e.instruction = "Go up & <b>stop</b>.";
  input.episodes = {e};
  input.plots[e.id] = "plots/7_0.png";
  const std::string html = render_html_report(input);
  EXPECT_NE(html.find("data-scan=\"house\" data-outcome=\"success\""), std::string::npos);
  EXPECT_NE(html.find("Go up &amp; &lt;b&gt;stop&lt;/b&gt;."), std::string::npos);
  EXPECT_EQ(html.find("<b>stop"), std::string::npos);
  EXPECT_NE(html.find("out/&lt;run&gt;"), std::string::npos);
  EXPECT_NE(html.find("<img class=\"plot\" src=\"plots/7_0.png\""), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);  // nothing fetched
  EXPECT_EQ(html.find("https://"), std::string::npos);
}

TEST(RunReport, EpisodeIdsBecomeSafeFileNames) {
  EXPECT_EQ(plot_file_name("4332_0"), "4332_0.png");
  EXPECT_EQ(plot_file_name("../x y"), "_.._x_y.png");
}

TEST(EpisodeRecord, AMalformedLineIsNamedWithItsNumber) {
  const auto file = std::filesystem::temp_directory_path() / "travel_report_test_episodes.jsonl";
  std::ofstream(file) << R"({"id": "a", "scan": "s"})" << "\n" << R"({"id": 3})" << "\n";
  try {
    read_episode_records(file);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(file.string() + ":2:"), std::string::npos) << error.what();
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace travel::report
