#include "common/eval/summary.hpp"

#include <gtest/gtest.h>

namespace travel {
namespace {

EpisodeResult result(const std::string& scan, std::vector<double> ndtw_per_repeat, bool close) {
  EpisodeResult r;
  r.episode.scan = scan;
  r.episode.reference = {"a"};
  r.any_hypothesis_close = close;
  for (double n : ndtw_per_repeat) {
    metrics::PathMetrics m;
    m.ndtw = n;
    m.sr = n > 0.5;
    m.ne = n > 0.5 ? 1.0 : 5.0;
    r.repeat_metrics.push_back(m);
    r.chosen.push_back(0);
  }
  return r;
}

TEST(Summary, MeanAndStdOverRepeats) {
  // Repeat means: (0.9 + 0.5) / 2 = 0.7, (0.9 + 0.9) / 2 = 0.9  ->  nDTW 0.8 ± 0.1.
  // Accuracy per repeat: 1/2 and 2/2 -> 0.75 ± 0.25.
  std::vector<EpisodeResult> results{result("s", {0.9, 0.9}, true), result("t", {0.5, 0.9}, false)};
  EpisodeResult failed;
  failed.error = "boom";
  failed.episode.scan = "s";
  results.push_back(failed);
  const Summary s = summarize(results, 2, 0.87);
  EXPECT_EQ(s.episodes, 3);
  EXPECT_EQ(s.errors, 1);
  EXPECT_EQ(s.unscored, 1);  // failed without scores: its scan could not be read
  EXPECT_EQ(s.overall.episodes, 2);
  EXPECT_NEAR(s.overall.ndtw, 0.8, 1e-12);
  EXPECT_NEAR(s.overall.ndtw_std, 0.1, 1e-12);
  EXPECT_NEAR(s.overall.accuracy, 0.75, 1e-12);
  EXPECT_NEAR(s.overall.accuracy_std, 0.25, 1e-12);
  EXPECT_NEAR(s.overall.hypothesis_accuracy, 0.5, 1e-12);
  EXPECT_NEAR(s.overall.sr, 0.75, 1e-12);
  EXPECT_NEAR(s.overall.ne, 2.0, 1e-12);
  ASSERT_EQ(s.per_scan.size(), 2u);
  EXPECT_NEAR(s.per_scan.at("t").ndtw, 0.7, 1e-12);
  const auto j = summary_to_json(s);
  EXPECT_EQ(j["per_scan"]["s"]["episodes"], 1);
  EXPECT_NE(summary_to_markdown(s).find("| **average** | 2 | 50.0 | 80.0 ± 10.0 | 75.0 ± 25.0 | 0 |"),
            std::string::npos);
}

}  // namespace
}  // namespace travel

namespace travel {
namespace {

metrics::PathMetrics scored(double ndtw, bool sr, double ne, double tl) {
  metrics::PathMetrics m;
  m.ndtw = ndtw;
  m.sr = sr;
  m.ne = ne;
  m.tl = tl;
  return m;
}

// Every submitted episode counts: a failed one with its never-moved scores, in `overall` and
// `per_scan`; the completed ones alone under `overall_completed`. By hand, one repeat each:
// completed (scan s): nDTW 0.9, SR 1, NE 1, TL 4; completed (scan t): nDTW 0.5, SR 0, NE 5, TL 2;
// failed (scan s), never moved: nDTW 0.2, SR 0, NE 6, TL 0.
TEST(Summary, FailedEpisodesCountAsTheAgentThatNeverMoved) {
  std::vector<EpisodeResult> results(3);
  results[0].episode.scan = "s";
  results[0].repeat_metrics = {scored(0.9, true, 1, 4)};
  results[0].chosen = {0};
  results[1].episode.scan = "t";
  results[1].repeat_metrics = {scored(0.5, false, 5, 2)};
  results[1].chosen = {0};
  results[2].episode.scan = "s";
  results[2].error = "grounding service failed";
  results[2].repeat_metrics = {scored(0.2, false, 6, 0)};
  const Summary s = summarize(results, 1, 0.87);
  EXPECT_EQ(s.errors, 1);
  EXPECT_EQ(s.unscored, 0);
  EXPECT_EQ(s.overall.episodes, 3);
  EXPECT_NEAR(s.overall.sr, 1.0 / 3, 1e-12);                   // (1 + 0 + 0) / 3
  EXPECT_NEAR(s.overall.ndtw, (0.9 + 0.5 + 0.2) / 3, 1e-12);
  EXPECT_NEAR(s.overall.ne, (1.0 + 5 + 6) / 3, 1e-12);
  EXPECT_NEAR(s.overall.tl, (4.0 + 2 + 0) / 3, 1e-12);
  EXPECT_NEAR(s.overall.accuracy, 1.0 / 3, 1e-12);
  EXPECT_EQ(s.overall_completed.episodes, 2);
  EXPECT_NEAR(s.overall_completed.sr, 0.5, 1e-12);
  EXPECT_NEAR(s.overall_completed.ndtw, 0.7, 1e-12);
  EXPECT_EQ(s.per_scan.at("s").episodes, 2);
  EXPECT_NEAR(s.per_scan.at("s").sr, 0.5, 1e-12);              // (1 + 0) / 2
  EXPECT_NEAR(s.per_scan.at("s").ne, 3.5, 1e-12);              // (1 + 6) / 2
  const auto j = summary_to_json(s);
  EXPECT_EQ(j["completed"], 2);
  EXPECT_FALSE(j.contains("unscored"));
  EXPECT_NEAR(j["overall_completed"]["sr"].get<double>(), 0.5, 1e-12);
  const std::string md = summary_to_markdown(s);
  EXPECT_EQ(md.find("**1 of 3 episodes failed"), std::string("# TRAVEL evaluation\n\n").size()) << md;
  EXPECT_NE(failures_line(s).find("SR 33.3 over all, 50.0 over the 2 completed"), std::string::npos) << failures_line(s);
}

// A scan where every episode failed keeps its row, at the never-moved scores.
TEST(Summary, AScanWhoseEpisodesAllFailedKeepsItsRow) {
  std::vector<EpisodeResult> results(2);
  results[0].episode.scan = "ok";
  results[0].repeat_metrics = {scored(1.0, true, 0, 3)};
  results[0].chosen = {0};
  results[1].episode.scan = "broken";
  results[1].error = "observations of scan broken do not parse";
  results[1].repeat_metrics = {scored(0.1, false, 9, 0)};
  const Summary s = summarize(results, 1, 0.87);
  ASSERT_EQ(s.per_scan.count("broken"), 1u);
  EXPECT_EQ(s.per_scan.at("broken").episodes, 1);
  EXPECT_NEAR(s.per_scan.at("broken").ne, 9.0, 1e-12);
  EXPECT_NE(summary_to_markdown(s).find("| broken | 1 |"), std::string::npos);
}

}  // namespace
}  // namespace travel
