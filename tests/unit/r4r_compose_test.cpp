// R4R by the published rule: on a small graph every joined path, distance, instruction and id is
// as the rule gives it, and on the shared data the counts are the field's (val seen 115 paths /
// 1,035 instructions, train 25,921 / 233,532).
#include "common/env/r4r_compose.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "common/core/error.hpp"
#include "common/core/json_file.hpp"
#include "common/env/data_root.hpp"
#include "common/env/r2r_episodes.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

// s1: n0 - n1 - n2 - n3 - n4, 2 m apart on a line; s2: m0 - m1 - m2, 1 m apart.
NavGraph line_of(const std::string& scan, const std::string& prefix, int nodes, double step) {
  std::vector<ViewpointId> ids;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < nodes; ++i) {
    ids.push_back(prefix + std::to_string(i));
    positions.emplace_back(step * i, 0.0, 0.0);
    if (i > 0) edges.emplace_back(i - 1, i);
  }
  return NavGraph(scan, ids, positions, edges);
}

struct Graphs {
  NavGraph s1 = line_of("s1", "n", 5, 2.0);
  NavGraph s2 = line_of("s2", "m", 3, 1.0);
  const NavGraph& operator()(const std::string& scan) const {
    if (scan == "s1") return s1;
    if (scan == "s2") return s2;
    throw Error("no scan " + scan);
  }
};

// s1's P1, P2, P3 with s2's Q1, Q2 between them: the scans come in first-entry order.
const char* kR2r = R"([
  {"scan": "s1", "path_id": 10, "path": ["n0", "n1", "n2"], "distance": 4.0, "heading": 0.5,
   "instructions": ["a1. ", "a2. "]},
  {"scan": "s2", "path_id": 40, "path": ["m0", "m1"], "distance": 1.0, "heading": 2.0, "instructions": ["q1 "]},
  {"scan": "s1", "path_id": 20, "path": ["n3", "n4"], "distance": 2.0, "heading": 1.0, "instructions": ["b1."]},
  {"scan": "s2", "path_id": 50, "path": ["m2", "m1"], "distance": 1.0, "heading": 3.0, "instructions": ["q2"]},
  {"scan": "s1", "path_id": 30, "path": ["n2", "n1"], "distance": 2.0, "heading": 1.5,
   "instructions": ["c1.", "c2.", "c3."]}
])";

nlohmann::json parsed(const char* text) { return parse_json_text(text, "test.json"); }

TEST(R4rCompose, EveryPairWithinTheDistanceIsJoinedByThePublishedRule) {
  const Graphs graphs;
  const R4rSet set = compose_r4r(parsed(kR2r), "test.json", std::cref(graphs));
  ASSERT_EQ(set.paths.size(), 5u) << set.paths.dump(1);
  // P1 -> P2: n2 to n3 is 2 m; A less its end + the joint n2, n3 + B less its start.
  const auto& p12 = set.paths[0];
  EXPECT_EQ(p12["path"], nlohmann::json({"n0", "n1", "n2", "n3", "n4"}));
  EXPECT_EQ(p12["distance"], 8.0);
  EXPECT_EQ(p12["heading"], 0.5);
  EXPECT_EQ(p12["instructions"], nlohmann::json({"a1. b1.", "a2. b1."}));
  EXPECT_EQ(p12["scan"], "s1");
  EXPECT_EQ(p12["path_id"], 0);
  EXPECT_EQ(p12["first_path_id"], 10);
  EXPECT_EQ(p12["second_path_id"], 20);
  EXPECT_EQ(p12["shortest_path"], nlohmann::json({"n0", "n1", "n2", "n3", "n4"}));
  EXPECT_EQ(p12["shortest_path_distance"], 8.0);
  // P1 -> P3: A's end is B's start (a joint of 0 m), and the path turns back on itself.
  const auto& p13 = set.paths[1];
  EXPECT_EQ(p13["path"], nlohmann::json({"n0", "n1", "n2", "n1"}));
  EXPECT_EQ(p13["distance"], 6.0);
  EXPECT_EQ(p13["instructions"].size(), 6u);
  EXPECT_EQ(p13["instructions"][1], "a1. c2.");
  EXPECT_EQ(p13["instructions"][3], "a2. c1.");
  EXPECT_EQ(p13["shortest_path"], nlohmann::json({"n0", "n1"}));
  EXPECT_EQ(p13["shortest_path_distance"], 2.0);
  EXPECT_EQ(p13["path_id"], 1);
  // P3 -> P1: n1 to n0, 2 m.
  const auto& p31 = set.paths[2];
  EXPECT_EQ(p31["path"], nlohmann::json({"n2", "n1", "n0", "n1", "n2"}));
  EXPECT_EQ(p31["distance"], 8.0);
  EXPECT_EQ(p31["heading"], 1.5);
  EXPECT_EQ(p31["shortest_path"], nlohmann::json({"n2"}));
  EXPECT_EQ(p31["shortest_path_distance"], 0.0);
  // s2 after all of s1, its ids going on: Q1 -> Q2 (m1 to m2, 1 m) and Q2 -> Q1 (m1 to m0).
  EXPECT_EQ(set.paths[3]["path"], nlohmann::json({"m0", "m1", "m2", "m1"}));
  EXPECT_EQ(set.paths[3]["scan"], "s2");
  EXPECT_EQ(set.paths[3]["path_id"], 3);
  EXPECT_EQ(set.paths[3]["instructions"], nlohmann::json({"q1 q2"}));
  EXPECT_EQ(set.paths[4]["path"], nlohmann::json({"m2", "m1", "m0", "m1"}));
  EXPECT_EQ(set.paths[4]["heading"], 3.0);
  EXPECT_EQ(set.instructions, 2u + 6u + 3u * 2u + 1u + 1u);
  // Of the 3 x 2 + 2 x 1 ordered pairs of distinct entries, P2 -> P1 (8 m), P2 -> P3 (4 m) and
  // P3 -> P2 (4 m) are too far; a path never follows itself (P2 -> P2 would be 2 m).
  EXPECT_EQ(set.filtered_by_distance, 3u);
}

TEST(R4rCompose, TheDistanceBoundsTheJoint) {
  const Graphs graphs;
  const R4rSet none_apart = compose_r4r(parsed(kR2r), "test.json", std::cref(graphs), 0.5);
  ASSERT_EQ(none_apart.paths.size(), 1u);  // P1 -> P3 alone, whose joint is 0 m
  EXPECT_EQ(none_apart.paths[0]["path"], nlohmann::json({"n0", "n1", "n2", "n1"}));
  EXPECT_EQ(compose_r4r(parsed(kR2r), "test.json", std::cref(graphs), 100.0).paths.size(), 8u);
}

TEST(R4rCompose, TheResultReadsAsAnR2rFileWithUniqueEpisodeIds) {
  const Graphs graphs;
  const R4rSet set = compose_r4r(parsed(kR2r), "test.json", std::cref(graphs));
  const auto episodes = parse_r2r_episodes(set.paths.dump(), "r4r.json");
  ASSERT_EQ(episodes.size(), set.instructions);
  std::set<std::string> ids;
  for (const auto& e : episodes) EXPECT_TRUE(ids.insert(e.id).second) << e.id;
  EXPECT_EQ(episodes.front().id, "0_0");
  EXPECT_EQ(episodes.back().id, "4_0");
  EXPECT_EQ(episodes[2].reference, (Path{"n0", "n1", "n2", "n1"}));
}

std::string error_of(const char* text) {
  const Graphs graphs;
  try {
    compose_r4r(parsed(text), "bad.json", std::cref(graphs));
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(R4rCompose, BadEntriesAreRefusedNamingTheEntry) {
  EXPECT_EQ(error_of(R"({"scan": "s1"})"), "bad.json: expected a JSON array of R2R paths");
  EXPECT_EQ(error_of(R"([{"path_id": 1}])"), "bad.json: entry 0: field 'scan' must be a string");
  EXPECT_EQ(error_of(R"([{"scan": "s1", "path_id": 7, "path": ["n0", "x9"], "distance": 2, "heading": 0,
                          "instructions": ["go"]}])"),
            "bad.json: entry 0 (path_id 7): viewpoint x9 is not in the connectivity of scan s1");
  EXPECT_EQ(error_of(R"([{"scan": "s1", "path_id": 7, "start": "n0", "instructions": ["go"]}])"),
            "bad.json: entry 0 (path_id 7): has no 'path' (R4R joins walked paths; an entry with 'start' alone has "
            "none)");
  EXPECT_EQ(error_of(R"([{"scan": "s1", "path_id": 7, "path": ["n0"], "distance": 2, "heading": 0,
                          "instructions": ["go"]}])"),
            "bad.json: entry 0 (path_id 7): field 'path' must list at least two viewpoints");
  EXPECT_EQ(error_of(R"([{"scan": "s1", "path_id": 7, "path": ["n0", "n1"], "distance": "far", "heading": 0,
                          "instructions": ["go"]}])"),
            "bad.json: entry 0 (path_id 7): field 'distance' must be a number");
  EXPECT_EQ(error_of(R"([{"scan": "s1", "path_id": 7, "path": ["n0", "n1"], "distance": 2, "heading": 0,
                          "instructions": []}])"),
            "bad.json: entry 0 (path_id 7): field 'instructions' must be a non-empty array of strings");
  EXPECT_NE(error_of(R"([{"scan": "s1", "path_id": 7, "path": ["n0", "n1"], "distance": 2, "instructions": ["go"]}])")
                .find("bad.json: entry 0 (path_id 7): "),
            std::string::npos);
  EXPECT_NE(error_of(R"([{"scan": "s1", "path_id": "x", "path": ["n0", "n1"]}])").find("entry 0: field 'path_id'"),
            std::string::npos);
  EXPECT_EQ(error_of(R"([{"scan": "s9", "path_id": 7}])"), "no scan s9");
}

// The shared data: the counts DUET's statistics table and R4R's README give.
R4rSet shared_r4r(const std::filesystem::path& data, const std::string& split) {
  const DataRoot root(data);
  std::map<std::string, NavGraph> graphs;
  const auto graph_of = [&](const std::string& scan) -> const NavGraph& {
    auto it = graphs.find(scan);
    if (it == graphs.end()) it = graphs.emplace(scan, NavGraph::from_connectivity(root.connectivity(scan), scan)).first;
    return it->second;
  };
  return compose_r4r(read_json_file(root.split(split)), split, graph_of);
}

TEST(R4rCompose, ValSeenHasTheFieldsCounts) {
  const auto data = testing::shared_data_root();
  if (data.empty()) GTEST_SKIP() << "no shared R2R data (set TRAVEL_DATA_ROOT or put it at ../shared/data)";
  const R4rSet set = shared_r4r(data, "val_seen");
  EXPECT_EQ(set.paths.size(), 115u);
  EXPECT_EQ(set.instructions, 1035u);
}

TEST(R4rCompose, TrainHasTheFieldsCounts) {
  const auto data = testing::shared_data_root();
  if (data.empty()) GTEST_SKIP() << "no shared R2R data (set TRAVEL_DATA_ROOT or put it at ../shared/data)";
  if (!std::filesystem::exists(DataRoot(data).split("train"))) GTEST_SKIP() << "no R2R_train.json under " << data;
  const R4rSet set = shared_r4r(data, "train");
  EXPECT_EQ(set.paths.size(), 25921u);
  EXPECT_EQ(set.instructions, 233532u);
}

}  // namespace
}  // namespace travel
