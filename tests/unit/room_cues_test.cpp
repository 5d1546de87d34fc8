// The goal-room term (common/method/room_cues.hpp, room_evidence.hpp): which room an
// instruction ends in, how many captions of a viewpoint show it, and what that adds to the
// node scores, counted once per scene and kept on disk.
#include "common/method/room_evidence.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "common/core/error.hpp"
#include "common/core/file_bytes.hpp"
#include "common/pipeline/episode_flow.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

TEST(GoalRoom, TheRoomEnteredLast) {
  EXPECT_EQ(goal_room("Walk past the sofa and into the kitchen."), "kitchen");
  EXPECT_EQ(goal_room("Go down the hall. Turn left and wait in the living room."), "living");
  EXPECT_EQ(goal_room("Walk through the bedroom and stop inside the bathroom"), "bathroom");
  EXPECT_EQ(goal_room("Enter the dinning room and stop by the table."), "dining") << "a common misspelling";
  EXPECT_EQ(goal_room("Go into the Laundry Room."), "laundry") << "case and a two-word name";
  EXPECT_EQ(goal_room("Walk to the end of the hallways"), "hallway") << "plural";
}

TEST(GoalRoom, NotARoomLeftPassedOrOnlyItsDoor) {
  EXPECT_EQ(goal_room("Exit the bedroom and stop by the stairs."), "");
  EXPECT_EQ(goal_room("Walk past the kitchen and stop at the plant."), "");
  EXPECT_EQ(goal_room("Stop at the bathroom door."), "");
  EXPECT_EQ(goal_room("Leave the office, then enter the bedroom."), "bedroom") << "the entered one, not the left one";
  EXPECT_EQ(goal_room("Turn right and stop next to the lamp."), "");
  EXPECT_EQ(goal_room(""), "");
}

TEST(GoalRoom, AShortLastSentenceDefersToTheOneBefore) {
  EXPECT_EQ(goal_room("Go up the stairs and enter the bathroom. Stop there."), "bathroom");
  EXPECT_EQ(goal_room("Go up the stairs and enter the bathroom. Then wait right next to the big mirror on the wall."), "")
      << "a long last sentence speaks for itself";
}

NodeObservation captioned(const std::string& down, const std::string& middle, const std::string& top) {
  NodeObservation o;
  o.has_captions = true;
  for (auto& sector : o.captions) sector = {down, middle, top};
  return o;
}

TEST(RoomCounts, CaptionsNamingTheRoomOrATypicalObject) {
  NodeObservation o = captioned("a wooden floor", "a kitchen with a stove", "a ceiling light");
  o.captions[0].middle = "a refrigerator in a room";
  o.captions[1].down = "a bed with white sheets";
  const RoomCounts counts = room_counts(o);
  EXPECT_EQ(counts[room_kind_index("kitchen")], 8) << "7 kitchens with a stove and 1 refrigerator";
  EXPECT_EQ(counts[room_kind_index("bedroom")], 1);
  EXPECT_EQ(counts[room_kind_index("bathroom")], 0);
  EXPECT_EQ(room_counts(NodeObservation{})[room_kind_index("kitchen")], 0) << "no captions, no evidence";
}

TEST(RoomCounts, EvidenceSaturatesAtThreeCaptions) {
  EXPECT_DOUBLE_EQ(room_evidence(0), 0.0);
  EXPECT_DOUBLE_EQ(room_evidence(1), 1.0 / 3);
  EXPECT_DOUBLE_EQ(room_evidence(3), 1.0);
  EXPECT_DOUBLE_EQ(room_evidence(24), 1.0);
}

TEST(RoomCounts, AnUnknownKindIsNamed) {
  try {
    room_kind_index("ballroom");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'ballroom'"), std::string::npos) << e.what();
  }
}

//  a - b - c, captions: a kitchen at c, a bed at b, nothing at a
std::shared_ptr<const Scene> three_rooms() {
  NavGraph graph("s", {"a", "b", "c"}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1}, {1, 2}});
  ObservationStore observations;
  observations.at("b") = captioned("a bed", "a bed", "a lamp");
  observations.at("c") = captioned("a kitchen", "a stove", "a kitchen");
  return std::make_shared<const Scene>(std::move(graph), nullptr, std::move(observations));
}

TEST(RoomEvidence, AddsTheWeightedEvidenceToEachNodesScore) {
  const auto scene = three_rooms();
  const RoomEvidence rooms({});
  std::vector<double> scores{0.5, 0.5, 0.5};
  rooms.add_to(*scene, "kitchen", 2.0, scores);
  EXPECT_EQ(scores, (std::vector<double>{0.5, 0.5, 2.5}));
  rooms.add_to(*scene, "bedroom", 1.0, scores);
  EXPECT_EQ(scores, (std::vector<double>{0.5, 1.5, 2.5}));
  std::vector<double> short_scores{0.5};
  EXPECT_THROW(rooms.add_to(*scene, "kitchen", 1.0, short_scores), Error) << "scores that do not fit the map";
}

TEST(RoomEvidence, CountsAreKeptOnDiskAndATornFileIsReplaced) {
  testing::TempDir dir;
  const auto scene = three_rooms();
  const auto counted = RoomEvidence(dir.path()).of(*scene);
  const auto files = testing::files_in(dir.path());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(*RoomEvidence(dir.path()).of(*scene), *counted) << "read back by another process";
  const std::string text = read_file_bytes(files[0]);
  const std::string prefix = "travel-rooms 1 ";  // the format, then the key
  ASSERT_TRUE(text.starts_with(prefix));
  const std::string key = text.substr(prefix.size(), text.find('\n') - prefix.size());
  EXPECT_TRUE(decode_scene_rooms(text, key));
  EXPECT_FALSE(decode_scene_rooms(text.substr(0, text.size() - 4), key)) << "torn before its end";
  EXPECT_FALSE(decode_scene_rooms(text, "another-key"));
  std::ofstream(files[0], std::ios::trunc) << text.substr(0, text.size() / 2);
  EXPECT_EQ(*RoomEvidence(dir.path()).of(*scene), *counted);
  EXPECT_EQ(read_file_bytes(files[0]), text) << "the torn file was replaced";
}

TEST(RoomEvidence, TheFlowAsksForTheGoalRoomOnlyWithNodeScores) {
  Episode e;
  e.id = "ep_0";
  e.scan = "s";
  e.instruction = "Walk down the hall and into the kitchen.";
  e.reference = {"a", "b", "c"};
  MethodOptions options;  // all_nodes, combined
  EpisodeFlow flow(e, options);
  flow.take_landmarks({"hall", "kitchen"});
  EXPECT_EQ(flow.retrieval_ask().goal_room, "kitchen");
  EXPECT_DOUBLE_EQ(flow.retrieval_ask().goal_room_weight, options.weights.goal_room);
  options.weights.goal_room = 0;
  EpisodeFlow unweighted(e, options);
  unweighted.take_landmarks({"hall", "kitchen"});
  EXPECT_EQ(unweighted.retrieval_ask().goal_room, "");
  options.weights.goal_room = 1;
  options.hypotheses = HypothesisMode::kTopK;
  options.ranking = Ranking::kAlignment;
  EpisodeFlow top_k(e, options);
  top_k.take_landmarks({"hall", "kitchen"});
  EXPECT_EQ(top_k.retrieval_ask().goal_room, "") << "top_k plans to the retriever's goals as they are";
}

}  // namespace
}  // namespace travel
