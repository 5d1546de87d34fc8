// `travel retrieve` on the demo world: one landmark's precision against a goal, and the paper's
// Table 1 (mean Precision@k of a run's last landmarks), as the README says.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/service_processes.hpp"

namespace travel::testing {
namespace {

TEST(RetrieveCommand, PrecisionOfOneLandmarkAndOfARunsLastLandmarks) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  TempDir dir;
  const auto world = make_demo_world(dir);
  const auto run = run_travel({"run", "--data", world.string(), "--out", dir.file("run")}, dir.file("run.stderr"));
  ASSERT_EQ(run.status, 0) << run.output();
  const auto first = nlohmann::json::parse(read_lines(dir.path() / "run" / "episodes.jsonl").front());
  const std::string goal = first["reference"].back();

  const auto one = run_travel({"retrieve", "--data", world.string(), "--scan", "demo_house", "--landmark",
                               first["landmarks"].back(), "--top-k", "4", "--relevant-near", goal},
                              dir.file("one.stderr"));
  ASSERT_EQ(one.status, 0) << one.output();
  EXPECT_NE(one.stdout.find("precision@4: "), std::string::npos) << one.stdout;
  EXPECT_NE(one.stdout.find("within 3 m of " + goal), std::string::npos) << one.stdout;

  const auto table = run_travel({"retrieve", "--data", world.string(), "--episodes", dir.file("run/episodes.jsonl"),
                                 "--top-k", "10"},
                                dir.file("table.stderr"));
  ASSERT_EQ(table.status, 0) << table.output();
  EXPECT_NE(table.stdout.find("precision@10 over "), std::string::npos) << table.stdout;
  EXPECT_NE(table.stdout.find("% near the goal"), std::string::npos) << table.stdout;
  // The run's summary.json carries the same Table 1, from the top 10 its episodes kept.
  const auto summary = nlohmann::json::parse(read_text_file(dir.file("run/summary.json")));
  const auto& p = summary["retrieval_precision_at_10"];
  ASSERT_TRUE(p.is_object()) << summary.dump();
  EXPECT_GT(p["pairs"].get<int>(), 0);
  EXPECT_NE(table.stdout.find("precision@10 over " + std::to_string(p["pairs"].get<int>()) + " (scan, last landmark) pairs"),
            std::string::npos)
      << table.stdout;
  char expected[120];
  std::snprintf(expected, sizeof expected, "%.1f %% near the goal, %.1f %% by object name",
                100 * p["near_goal"].get<double>(), 100 * p["by_name"].get<double>());
  EXPECT_NE(table.stdout.find(expected), std::string::npos) << expected << "\n" << table.stdout;
  EXPECT_EQ(first["retrieved_last"].size(), 10u);

  const auto wrong = run_travel({"retrieve", "--data", world.string(), "--scan", "demo_house", "--landmark", "bed",
                                 "--relevant-near", "no-such-viewpoint"},
                                dir.file("wrong.stderr"));
  EXPECT_NE(wrong.status, 0);
  EXPECT_NE(wrong.output().find("no-such-viewpoint is not a viewpoint of scan demo_house"), std::string::npos)
      << wrong.output();
  const auto neither = run_travel({"retrieve", "--data", world.string()}, dir.file("neither.stderr"));
  EXPECT_NE(neither.status, 0);
  EXPECT_NE(neither.output().find("needs --scan and --landmark (or --episodes)"), std::string::npos) << neither.output();
}

}  // namespace
}  // namespace travel::testing
