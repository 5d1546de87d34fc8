// `travel retrieve` on the demo world: one landmark's precision against a goal, and the paper's
// Table 1 (mean Precision@k of a run's last landmarks), as the README says.
#include <cctype>
#include <sstream>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/env/nav_graph.hpp"
#include "tests/support/service_processes.hpp"

namespace travel::testing {
namespace {

// The viewpoints of the ranked table `travel retrieve` prints ("rank  score ... viewpoint" rows).
std::vector<std::string> ranked_viewpoints(const std::string& stdout_text) {
  std::vector<std::string> viewpoints;
  std::istringstream in(stdout_text);
  bool table = false;
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("rank  score")) {
      table = true;
      continue;
    }
    if (!table || line.empty() || !std::isdigit(static_cast<unsigned char>(line[0]))) {
      table = false;
      continue;
    }
    viewpoints.push_back(line.substr(line.find_last_of(' ') + 1));
  }
  return viewpoints;
}

std::string lower_last_word(const std::string& text) {
  std::istringstream in(text);
  std::string word, last;
  while (in >> word) last = word;
  for (char& c : last) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return last;
}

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
  // The two precisions, counted here from the four nodes it lists: geodesic distance to the goal
  // under 3 m, and an annotated object whose name holds the landmark's last word, each over 4.
  const auto top = ranked_viewpoints(one.stdout);
  ASSERT_EQ(top.size(), 4u) << one.stdout;
  const auto graph = NavGraph::from_connectivity(world / "mp3d/connectivity/demo_house_connectivity.json", "demo_house");
  const auto objects = nlohmann::json::parse(read_text_file((world / "observations/objects/demo_house.json").string()));
  const std::string head = lower_last_word(first["landmarks"].back().get<std::string>());
  int near = 0, named = 0;
  for (const auto& node : top) {
    near += graph.distance(node, goal) < 3.0;
    bool has_name = false;
    for (const auto& object : objects.value(node, nlohmann::json::array())) {
      std::string name = object["name"].get<std::string>();
      for (char& c : name)
        c = (c == '#' || c == '_' || c == '-') ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      std::istringstream words(name);
      for (std::string w; words >> w;) has_name = has_name || w == head;
    }
    named += has_name;
  }
  char expected_one[200];
  std::snprintf(expected_one, sizeof expected_one,
                "precision@4: %.1f %% within 3 m of %s, %.1f %% where an object named by its last word is annotated",
                100.0 * near / 4, goal.c_str(), 100.0 * named / 4);
  EXPECT_NE(one.stdout.find(expected_one), std::string::npos) << expected_one << "\n" << one.stdout;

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
