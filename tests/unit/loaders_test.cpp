// Loaders against bad input: a clear travel::Error naming the file and entry, never a crash.
#include <gtest/gtest.h>

#include <functional>
#include <set>

#include "common/core/error.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/env/nav_graph.hpp"
#include "common/env/observations.hpp"
#include "common/env/world.hpp"
#include "common/pipeline/scoring.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

using testing::error_of;
using testing::TempDir;

// Three viewpoints in a row, the third excluded; "b" sees "c" but "c" is not included.
const char* kConnectivity = R"([
 {"image_id":"a","pose":[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],"included":true,"visible":[false,true,true],"unobstructed":[false,true,false],"height":1.5},
 {"image_id":"b","pose":[1,0,0,3, 0,1,0,4, 0,0,1,0, 0,0,0,1],"included":true,"visible":[true,false,true],"unobstructed":[true,false,true],"height":1.5},
 {"image_id":"c","pose":[1,0,0,6, 0,1,0,8, 0,0,1,0, 0,0,0,1],"included":false,"visible":[true,true,false],"unobstructed":[false,true,false],"height":1.5}
])";

TEST(Connectivity, ReadsIncludedViewpointsAndEdges) {
  TempDir dir;
  const auto file = dir.write("s_connectivity.json", kConnectivity);
  const NavGraph g = NavGraph::from_connectivity(file, "s");
  EXPECT_EQ(g.size(), 2);
  EXPECT_FALSE(g.contains("c"));
  EXPECT_EQ(g.neighbours(0), std::vector<int>{1});
  EXPECT_DOUBLE_EQ(g.distance("a", "b"), 5.0);
}

TEST(Connectivity, MissingFileNamesThePath) {
  EXPECT_NE(error_of([] { NavGraph::from_connectivity("/nonexistent/x_connectivity.json", "x"); })
                .find("/nonexistent/x_connectivity.json"),
            std::string::npos);
}

TEST(Connectivity, MalformedJsonNamesTheFile) {
  TempDir dir;
  const auto file = dir.write("bad_connectivity.json", "[{\"image_id\": ");
  const std::string e = error_of([&] { NavGraph::from_connectivity(file, "bad"); });
  EXPECT_NE(e.find("bad_connectivity.json"), std::string::npos);
  EXPECT_NE(e.find("malformed JSON"), std::string::npos);
}

TEST(Connectivity, MissingFieldNamesTheEntry) {
  TempDir dir;
  const auto file = dir.write("s_connectivity.json", R"([{"image_id":"a","included":true,"unobstructed":[false]}])");
  const std::string e = error_of([&] { NavGraph::from_connectivity(file, "s"); });
  EXPECT_NE(e.find("entry 0"), std::string::npos);
  EXPECT_NE(e.find("pose"), std::string::npos);
}

TEST(Connectivity, EachKindOfBadEntryNamesTheEntryAndField) {
  const std::string pose = R"("pose":[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1])";
  const std::vector<std::pair<std::string, std::string>> cases{
      {R"({"a": 1})", "expected a JSON array of viewpoints"},
      {"3", "expected a JSON array of viewpoints"},
      {R"([[true]])", "entry 0: expected an object"},
      {R"([{"included":true,"image_id":"a",)" + pose + R"(,"unobstructed":[false]}, 7])", "entry 1: expected an object"},
      {R"([{"image_id":"a"}])", "entry 0: field 'included' is missing"},
      {R"([{"included":"yes"}])", "entry 0: field 'included' must be true or false"},
      {R"([{"included":true,"image_id":"a","pose":[1,2,3],"unobstructed":[false]}])", "entry 0: field 'pose' must hold 16 numbers"},
      {R"([{"included":true,"image_id":"a","pose":[1,0,0,"x", 0,1,0,0, 0,0,1,0, 0,0,0,1],"unobstructed":[false]}])",
       "entry 0: field 'pose' must hold 16 numbers"},
      {R"([{"included":true,"image_id":7,)" + pose + R"(,"unobstructed":[false]}])", "entry 0: field 'image_id' must be a string"},
      {R"([{"included":true,)" + pose + R"(,"unobstructed":[false]}])", "entry 0: field 'image_id' is missing"},
      {R"([{"included":true,"image_id":"a",)" + pose + R"(,"unobstructed":{"b":true}}])",
       "entry 0: field 'unobstructed' must be an array of one flag per viewpoint"},
      {R"([{"included":true,"image_id":"a",)" + pose + R"(,"unobstructed":[false,true]}])",
       "entry 0: field 'unobstructed' must be an array of one flag per viewpoint"},
      {R"([{"included":true,"image_id":"a",)" + pose + R"(,"unobstructed":[false]}] x)", "malformed JSON"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string e = error_of([&] { NavGraph::parse_connectivity(text, "s_connectivity.json", "s"); });
    EXPECT_NE(e.find("s_connectivity.json"), std::string::npos) << text << " -> " << e;
    EXPECT_NE(e.find(expected), std::string::npos) << text << " -> " << e;
  }
}

TEST(Connectivity, FieldsNobodyReadsMayHoldAnythingAndARepeatedKeyCountsOnce) {
  // "visible" and "height" hold nested junk; b's second "included" wins; c is excluded, so its
  // broken fields are never looked at; flags that are not the boolean true make no edge.
  const NavGraph g = NavGraph::parse_connectivity(R"([
    {"image_id":"a","pose":[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],"included":true,"visible":[[1,{"x":[]}],null],
     "unobstructed":[false,true,true],"height":{"m":[1.5]}},
    {"image_id":"b","pose":[1,0,0,3, 0,1,0,4, 0,0,1,0, 0,0,0,1],"included":false,"included":true,
     "unobstructed":[true,false,1]},
    {"image_id":5,"pose":"none","included":false,"unobstructed":null}
  ])",
                                                  "s_connectivity.json", "s");
  EXPECT_EQ(g.size(), 2);
  EXPECT_EQ(g.neighbours(0), std::vector<int>{1});
  EXPECT_DOUBLE_EQ(g.distance("a", "b"), 5.0);
  const NavGraph no_edges = NavGraph::parse_connectivity(R"([
    {"image_id":"a","pose":[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],"included":true,"unobstructed":[false,"true"]},
    {"image_id":"b","pose":[1,0,0,3, 0,1,0,4, 0,0,1,0, 0,0,0,1],"included":true,"unobstructed":[[true],false]}
  ])",
                                                         "s_connectivity.json", "s");
  EXPECT_TRUE(no_edges.neighbours(0).empty());
}

TEST(Episodes, OneEpisodePerInstructionFilteredByScan) {
  TempDir dir;
  const auto file = dir.write("R2R_x.json", R"([
    {"distance":5,"scan":"s","path_id":7,"path":["a","b"],"heading":1.5,"instructions":["go","walk","move"]},
    {"distance":5,"scan":"t","path_id":8,"path":["a","b"],"heading":0,"instructions":["go"]}])");
  const auto all = load_r2r_episodes(file);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[1].id, "7_1");
  EXPECT_EQ(all[1].instruction, "walk");
  EXPECT_DOUBLE_EQ(all[1].heading, 1.5);
  EXPECT_EQ(load_r2r_episodes(file, {"t"}).size(), 1u);
  EXPECT_EQ(load_r2r_paths(file).size(), 2u);
}

TEST(Episodes, BadEntryNamesFileEntryAndField) {
  TempDir dir;
  const auto file = dir.write("R2R_x.json", R"([{"scan":"s","path_id":7,"path":["a"],"instructions":["go"]},
                                               {"scan":"s","path_id":9,"instructions":["go"]}])");
  const std::string e = error_of([&] { load_r2r_episodes(file); });
  EXPECT_NE(e.find("R2R_x.json"), std::string::npos);
  EXPECT_NE(e.find("entry 1"), std::string::npos);
  EXPECT_NE(e.find("path"), std::string::npos);
}

// REVERIE's entries: one per (path, target object), the path repeating across objects.
const char* kReverie = R"([
  {"id":"7_66","objId":66,"scan":"s","path_id":7,"path":["a","b"],"heading":1.5,"instructions":["clean the table","wipe the table"]},
  {"id":"7_70","objId":70,"scan":"s","path_id":7,"path":["a","b"],"heading":1.5,"instructions":["fetch the lamp"]}])";

TEST(Episodes, AReverieFileIsToldByItsFieldsAndNamedAsItsEvaluationNamesIt) {
  TempDir dir;
  const auto file = dir.write("REVERIE_x.json", kReverie);
  for (const auto& episodes : {load_r2r_episodes(file), load_r2r_episodes(file, {}, Task::kReverie)}) {
    ASSERT_EQ(episodes.size(), 3u);
    EXPECT_EQ(episodes[0].id, "7_66_0");
    EXPECT_EQ(episodes[1].id, "7_66_1");
    EXPECT_EQ(episodes[2].id, "7_70_0");
    EXPECT_EQ(episodes[2].task, Task::kReverie);
    EXPECT_EQ(episodes[2].target_object, 70);
    EXPECT_EQ(episodes[2].path_id, 7);
    EXPECT_EQ(episodes[1].instruction, "wipe the table");
  }
  const auto r2r = load_r2r_episodes(dir.write("R2R_x.json", R"([
    {"scan":"s","path_id":7,"path":["a","b"],"instructions":["go"]}])"));
  EXPECT_EQ(r2r.at(0).task, Task::kR2R);
  EXPECT_EQ(r2r.at(0).target_object, -1);
  EXPECT_EQ(r2r.at(0).id, "7_0");
}

TEST(Episodes, AnEntryOfTheOtherTaskIsRefusedNamingTheEntryAndField) {
  TempDir dir;
  const auto reverie = dir.write("REVERIE_x.json", kReverie);
  std::string e = error_of([&] { load_r2r_episodes(reverie, {}, Task::kR2R); });
  EXPECT_NE(e.find("REVERIE_x.json: entry 0 (path_id 7): has 'objId'"), std::string::npos) << e;
  EXPECT_NE(e.find("--task reverie"), std::string::npos) << e;
  const auto r2r = dir.write("R2R_x.json", R"([{"scan":"s","path_id":7,"path":["a","b"],"instructions":["go"]}])");
  e = error_of([&] { load_r2r_episodes(r2r, {}, Task::kReverie); });
  EXPECT_NE(e.find("R2R_x.json: entry 0 (path_id 7): no field 'objId'"), std::string::npos) << e;
  const auto mixed = dir.write("mixed.json", R"([
    {"id":"7_66","objId":66,"scan":"s","path_id":7,"path":["a","b"],"instructions":["go"]},
    {"scan":"s","path_id":8,"path":["a","b"],"instructions":["go"]}])");
  e = error_of([&] { load_r2r_episodes(mixed); });
  EXPECT_NE(e.find("entry 1 (path_id 8): no field 'objId'"), std::string::npos) << e;
  const auto misnamed = dir.write("misnamed.json", R"([
    {"id":"7_67","objId":66,"scan":"s","path_id":7,"path":["a","b"],"instructions":["go"]}])");
  e = error_of([&] { load_r2r_episodes(misnamed); });
  EXPECT_NE(e.find("field 'id' is \"7_67\", not 7_66"), std::string::npos) << e;
  const auto not_a_number = dir.write("nan.json", R"([
    {"objId":"big","scan":"s","path_id":7,"path":["a","b"],"instructions":["go"]}])");
  e = error_of([&] { load_r2r_episodes(not_a_number); });
  EXPECT_NE(e.find("field 'objId'"), std::string::npos) << e;
}

TEST(Episodes, TheSharedReverieFilesHaveUniqueIdsAsTheirEvaluationCountsThem) {
  const std::filesystem::path data = TRAVEL_SOURCE_DIR "/../shared/data/reverie";
  if (!std::filesystem::exists(data / "REVERIE_val_seen.json")) GTEST_SKIP() << "no " << data;
  for (const auto& [name, count] : {std::pair{"REVERIE_val_seen.json", 1423u}, std::pair{"REVERIE_train.json", 10290u}}) {
    const auto episodes = load_r2r_episodes(data / name);
    std::set<std::string> ids;
    for (const auto& e : episodes) ids.insert(e.id);
    EXPECT_EQ(episodes.size(), count) << name;
    EXPECT_EQ(ids.size(), count) << name;
  }
  EXPECT_EQ(load_r2r_episodes(data / "REVERIE_val_seen.json").front().id, "1357_66_0");
}

TEST(Episodes, AFileCutMidEntryIsNamedAsEndingEarly) {
  TempDir dir;
  const std::string whole = R"([{"scan":"s","path_id":7,"path":["a","b"],"instructions":["go"]},
                                {"scan":"s","path_id":8,"path":["a","b"],"instructions":["walk to the door"]}])";
  ASSERT_EQ(load_r2r_episodes(dir.write("R2R_whole.json", whole)).size(), 2u);
  for (const size_t cut : {whole.find("\"path_id\":8") + 4, whole.find("walk to") + 3, whole.size() - 2}) {
    SCOPED_TRACE(cut);
    const auto file = dir.write("R2R_cut.json", whole.substr(0, cut));
    const std::string e = error_of([&] { load_r2r_episodes(file); });
    EXPECT_NE(e.find(file.string() + ": malformed JSON"), std::string::npos) << e;
    EXPECT_NE(e.find("the text ends before the JSON does (cut short?)"), std::string::npos) << e;
    EXPECT_EQ(error_of([&] { load_r2r_paths(file); }), e);
  }
}

TEST(Episodes, MalformedJsonThatIsNotCutShortIsNotCalledCut) {
  TempDir dir;
  const auto file = dir.write("R2R_bad.json", R"([{"scan": "s", "path_id": 7,, "path": ["a"]}])");
  const std::string e = error_of([&] { load_r2r_episodes(file); });
  EXPECT_NE(e.find(file.string() + ": malformed JSON"), std::string::npos) << e;
  EXPECT_EQ(e.find("cut short"), std::string::npos) << e;
}

TEST(Episodes, AnIdTheFileHoldsTwiceIsRefusedNamingFileIdAndBothEntries) {
  TempDir dir;
  // path_id 7 twice (as REVERIE's files do): its episodes 7_0 would be two episodes of one id.
  const auto file = dir.write("R2R_x.json", R"([{"scan":"s","path_id":7,"path":["a","b"],"instructions":["go"]},
                                               {"scan":"s","path_id":8,"path":["a","b"],"instructions":["go"]},
                                               {"scan":"t","path_id":7,"path":["c","d"],"instructions":["walk","run"]}])");
  for (const auto& e : {error_of([&] { load_r2r_episodes(file); }), error_of([&] { load_r2r_paths(file); })}) {
    EXPECT_NE(e.find("R2R_x.json: entry 2 (path_id 7)"), std::string::npos) << e;
    EXPECT_NE(e.find("already that of entry 0"), std::string::npos) << e;
  }
  EXPECT_NE(error_of([&] { load_r2r_episodes(file); }).find("duplicate episode id '7_0'"), std::string::npos);
  EXPECT_NE(error_of([&] { load_r2r_paths(file); }).find("duplicate episode id '7'"), std::string::npos);
  // Only the episodes kept count: scan t alone has path_id 7 once.
  EXPECT_EQ(load_r2r_episodes(file, {"t"}).size(), 2u);
}

TEST(Episodes, UnknownViewpointIsNamed) {
  TempDir dir;
  const auto file = dir.write("s_connectivity.json", kConnectivity);
  Scene scene(NavGraph::from_connectivity(file, "s"), nullptr, ObservationStore());
  Episode e;
  e.id = "7_0";
  e.scan = "s";
  e.reference = {"a", "ghost"};
  const std::string message = error_of([&] { validate_episode(scene, e); });
  EXPECT_NE(message.find("7_0"), std::string::npos);
  EXPECT_NE(message.find("ghost"), std::string::npos);
}

TEST(Observations, ParsesCaptionSectorsAndObjects) {
  TempDir dir;
  const auto captions = dir.write("c.json", R"({"a": "heading 0 - 45:\ndown: a rug\nmiddle: a sofa\ntop: a lamp\nheading 45 - 90:\ndown: a floor\nmiddle: a kitchen\ntop: a ceiling\n"})");
  const auto objects = dir.write("o.json", R"({"a": [{"id": 3, "name": "kitchen#cabinet", "views": [13, 14]}]})");
  const auto store = ObservationStore::load(captions, objects);
  const NodeObservation* a = store.find("a");
  ASSERT_NE(a, nullptr);
  EXPECT_TRUE(a->has_captions);
  EXPECT_EQ(a->captions[0].middle, "a sofa");
  EXPECT_EQ(a->captions[1].middle, "a kitchen");
  ASSERT_EQ(a->objects.size(), 1u);
  EXPECT_EQ(a->objects[0].views, (std::vector<int>{13, 14}));
  EXPECT_EQ(store.find("b"), nullptr);
}

TEST(Observations, MalformedCaptionsNameFileAndViewpoint) {
  TempDir dir;
  const auto captions = dir.write("c.json", R"({"vp9": "no sectors here"})");
  const std::string e = error_of([&] { ObservationStore::load(captions, dir.path() / "none.json"); });
  EXPECT_NE(e.find("c.json"), std::string::npos);
  EXPECT_NE(e.find("vp9"), std::string::npos);
}

TEST(World, TrainTrajectoryMapKeepsOnlyVisitedViewpoints) {
  TempDir dir;
  dir.write("mp3d/connectivity/s_connectivity.json", kConnectivity);
  dir.write("r2r/R2R_train.json", R"([{"scan":"s","path_id":1,"path":["b"],"instructions":["x"]}])");
  World world(DataRoot(dir.path()), MapKind::kTrainTrajectories);
  const auto scene = world.scene("s");
  EXPECT_EQ(scene->full_graph().size(), 2);
  EXPECT_EQ(scene->planning_map().size(), 1);
  EXPECT_TRUE(scene->planning_map().contains("b"));
}

}  // namespace
}  // namespace travel
