// The service codec's matrices (one packed field of cells, checked on decode), the alignment
// request (each node's cells once, the paths as indices into them) and hypotheses themselves
// (a table of each node once and index paths).
#include <cmath>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "common/core/error.hpp"
#include "common/net/service_error.hpp"
#include "common/services/codec.hpp"

namespace travel::services {
namespace {

TEST(CodecMatrix, RoundTripKeepsEveryCellIncludingNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const GroundingMatrix matrix = {{1.0, 0.0, 0.25}, {nan, 0.5, 1.0}};
  v1::Matrix message;
  to_proto(matrix, &message);
  EXPECT_EQ(message.row_count(), 2u);
  EXPECT_EQ(message.column_count(), 3u);
  EXPECT_EQ(message.cells_size(), 6);
  v1::Matrix parsed;
  ASSERT_TRUE(parsed.ParseFromString(message.SerializeAsString()));
  const GroundingMatrix back = from_proto(parsed);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0], matrix[0]);
  EXPECT_TRUE(std::isnan(back[1][0]));
  EXPECT_EQ(back[1][1], 0.5);
  EXPECT_EQ(back[1][2], 1.0);

  v1::Matrix empty;
  to_proto(GroundingMatrix{}, &empty);
  EXPECT_TRUE(from_proto(empty).empty());
  v1::Matrix rows_without_columns;
  to_proto(GroundingMatrix{{}, {}}, &rows_without_columns);
  EXPECT_EQ(from_proto(rows_without_columns), (GroundingMatrix{{}, {}}));
}

TEST(CodecMatrix, CountsThatDisagreeWithTheCellsAreRefusedNamingTheMessage) {
  v1::Matrix message;
  message.set_row_count(2);
  message.set_column_count(3);
  for (int i = 0; i < 5; ++i) message.add_cells(1.0);
  try {
    (void)from_proto(message);
    FAIL() << "a 2 x 3 matrix of 5 cells was accepted";
  } catch (const net::ServiceError& e) {
    EXPECT_EQ(e.code(), v1::STATUS_CODE_INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.what()).find("travel.v1.Matrix: 2 x 3 but 5 cells"), std::string::npos) << e.what();
  }
  v1::Matrix tall;
  tall.set_row_count(4000000000u);  // no cells: 0 columns; would allocate billions of rows
  EXPECT_THROW((void)from_proto(tall), net::ServiceError);
  v1::Matrix huge;
  huge.set_row_count(4096);
  huge.set_column_count(1u << 31);  // 2^43 cells claimed: the product is checked in 64 bits
  EXPECT_THROW((void)from_proto(huge), net::ServiceError);
}

TEST(CodecMatrix, ARaggedMatrixIsNotSent) {
  v1::Matrix message;
  EXPECT_THROW(to_proto(GroundingMatrix{{1.0, 2.0}, {3.0}}, &message), Error);
}

// An alignment request sends each node's cells once (not once per path through it) and gives
// the ranking back every hypothesis's matrix and path features.
TEST(CodecAlignmentRequest, CarriesEachNodeOnceAndGivesBackEveryHypothesisMatrix) {
  const std::vector<Hypothesis> hypotheses{{"g1", 0.75, {"s", "a", "g1"}, -35.5, 0.0, 7.5, "LR"},
                                           {"a", 0.5, {"s", "a"}, -35.5, 0.25, 3.0, "L"},
                                           {"s", 0.0, {"s"}, 0.0, -2.5}};
  MethodOptions options;
  options.lazy_grounding = false;
  GroundingSchedule schedule(hypotheses, 2, "", options);
  schedule.record({"s", "a"}, {{0.25, 0.0}, {1.0, 0.5}});  // g1 is not grounded: its cells are 1
  v1::AlignmentRequest request;
  to_proto(schedule, &request);
  EXPECT_EQ(request.node_cells().row_count(), 2u);
  EXPECT_EQ(request.node_cells().column_count(), 3u);
  v1::AlignmentRequest parsed;
  ASSERT_TRUE(parsed.ParseFromString(request.SerializeAsString()));
  const RankingInputs back = from_proto(parsed);
  EXPECT_EQ(back.matrices, schedule.ranking_matrices());
  EXPECT_EQ(back.matrices[0], (GroundingMatrix{{0.25, 0.0, 1.0}, {1.0, 0.5, 1.0}}));
  ASSERT_EQ(back.paths.size(), 3u);
  for (size_t h = 0; h < 3; ++h) {
    EXPECT_EQ(back.paths[h].goal_score, schedule.paths()[h].goal_score);
    EXPECT_EQ(back.paths[h].hops, schedule.paths()[h].hops);
    EXPECT_EQ(back.paths[h].first_turn_deg, schedule.paths()[h].first_turn_deg);
    EXPECT_EQ(back.paths[h].rise, schedule.paths()[h].rise);
    EXPECT_EQ(back.paths[h].metres, schedule.paths()[h].metres);
    EXPECT_EQ(back.paths[h].actions, schedule.paths()[h].actions);
  }
  EXPECT_EQ(back.paths[0].actions, "LR");
  EXPECT_EQ(back.paths[0].metres, 7.5);
  EXPECT_EQ(back.paths[0].hops, 2);
  EXPECT_EQ(back.paths[2].hops, 0);
}

TEST(CodecAlignmentRequest, ARequestThatIsNotOneIsRefusedNamingWhatIsWrong) {
  MethodOptions options;
  options.lazy_grounding = false;
  GroundingSchedule schedule({{"b", 0.5, {"a", "b"}, 0.0, 0.0}, {"c", 0.25, {"a", "c"}, 0.0, 0.0}}, 1, "", options);
  v1::AlignmentRequest good;
  to_proto(schedule, &good);
  const std::vector<std::pair<std::string, std::function<void(v1::AlignmentRequest&)>>> broken{
      {"goal_scores", [](auto& r) { r.add_path_ends(5); }},                   // more ends than features
      {"rise", [](auto& r) { r.clear_rise(); }},
      {"metres", [](auto& r) { r.clear_metres(); }},
      {"actions", [](auto& r) { r.clear_actions(); }},
      {"without nodes", [](auto& r) { r.set_path_ends(1, 2); }},             // an empty path
      {"path_ends end at", [](auto& r) { r.add_path_nodes(0); }},            // a node after the last end
      {"path_nodes[3] = 3", [](auto& r) { r.set_path_nodes(3, 3); }},        // past node_cells' 3 columns
      {"path_nodes[0] = -1", [](auto& r) { r.set_path_nodes(0, -1); }},
      {"travel.v1.Matrix: 1 x 3 but 2 cells", [](auto& r) { r.mutable_node_cells()->mutable_cells()->RemoveLast(); }}};
  for (const auto& [what, breaking] : broken) {
    v1::AlignmentRequest request = good;
    breaking(request);
    try {
      (void)from_proto(request);
      ADD_FAILURE() << "a request with a broken " << what << " was accepted";
    } catch (const net::ServiceError& e) {
      EXPECT_EQ(e.code(), v1::STATUS_CODE_INVALID_ARGUMENT);
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(from_proto(good).matrices.size(), 2u);
}

// Hypotheses travel as a table (each node once, paths as indices) and come back the same.
TEST(CodecHypotheses, ATableCarriesTheHypothesesAndTheirSharedNodesOnce) {
  const std::string start = "start-0123456789abcdef0123456789", a = "node-a-0123456789abcdef012345678",
                    b = "node-b-0123456789abcdef012345678";
  const std::vector<Hypothesis> hypotheses{{a, 0.75, {start, a}, -30.0, 0.5, 2.5, "U"},
                                           {b, 0.25, {start, a, b}, -30.0, 1.25, 4.75, "UR"},
                                           {start, 0.0, {start}, 0.0, 0.0},
                                           {b, -1.0, {start, a}, 180.0, -2.25}};  // a goal off its path
  v1::PathsReply reply;
  to_proto(HypothesisTable::of(hypotheses), reply.mutable_hypotheses());
  EXPECT_EQ(reply.hypotheses().nodes_size(), 3);
  v1::PathsReply parsed;
  ASSERT_TRUE(parsed.ParseFromString(reply.SerializeAsString()));
  const HypothesisTable table = from_proto(std::move(*parsed.mutable_hypotheses()));
  ASSERT_EQ(table.size(), hypotheses.size());
  const std::vector<Hypothesis> back = table.hypotheses();
  for (size_t h = 0; h < hypotheses.size(); ++h) {
    EXPECT_EQ(back[h].goal, hypotheses[h].goal);
    EXPECT_EQ(back[h].goal_score, hypotheses[h].goal_score);
    EXPECT_EQ(back[h].path, hypotheses[h].path);
    EXPECT_EQ(back[h].first_turn_deg, hypotheses[h].first_turn_deg);
    EXPECT_EQ(back[h].rise, hypotheses[h].rise);
    EXPECT_EQ(back[h].metres, hypotheses[h].metres);
    EXPECT_EQ(back[h].actions, hypotheses[h].actions);
  }
  const std::vector<Hypothesis> some = table.hypotheses({3, 1});
  ASSERT_EQ(some.size(), 2u);
  EXPECT_EQ(some[0].path, hypotheses[3].path);
  EXPECT_EQ(some[1].goal, hypotheses[1].goal);
  const auto features = table.path_features(), wanted = path_features(hypotheses);
  for (size_t h = 0; h < hypotheses.size(); ++h) {
    EXPECT_EQ(features[h].hops, wanted[h].hops);
    EXPECT_EQ(features[h].goal_score, wanted[h].goal_score);
    EXPECT_EQ(features[h].metres, wanted[h].metres);
  }
}

TEST(CodecHypotheses, ATableThatIsNotOneIsRefusedNamingWhatIsWrong) {
  v1::HypothesisTable good;
  to_proto(HypothesisTable::of({{"b", 0.5, {"a", "b"}, 0.0, 0.0}, {"c", 0.25, {"a", "c"}, 0.0, 0.0}}), &good);
  const std::vector<std::pair<std::string, std::function<void(v1::HypothesisTable&)>>> broken{
      {"path_ends", [](auto& t) { t.add_path_ends(4); }},                  // more ends than goals
      {"without nodes", [](auto& t) { t.set_path_ends(1, 2); }},          // an empty path
      {"path_ends end at", [](auto& t) { t.add_path_nodes(0); }},         // a node after the last end
      {"path_nodes[3] = 7", [](auto& t) { t.set_path_nodes(3, 7); }},     // out of range
      {"path_nodes[0] = -1", [](auto& t) { t.set_path_nodes(0, -1); }},
      {"goals[1] = 3", [](auto& t) { t.set_goals(1, 3); }},
      {"'a' is listed twice", [](auto& t) { t.set_nodes(1, "a"); }},
      {"rise", [](auto& t) { t.clear_rise(); }}};
  for (const auto& [what, breaking] : broken) {
    v1::HypothesisTable table = good;
    breaking(table);
    try {
      (void)from_proto(std::move(table));
      ADD_FAILURE() << "a table with a broken " << what << " was accepted";
    } catch (const net::ServiceError& e) {
      EXPECT_EQ(e.code(), v1::STATUS_CODE_INVALID_ARGUMENT);
      EXPECT_NE(std::string(e.what()).find("travel.v1.HypothesisTable"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(from_proto(v1::HypothesisTable(good)).size(), 2u);
}

// REVERIE's target travels with the episode (for the evaluator) and the object pointed at with
// the result; an R2R episode carries neither.
TEST(CodecEpisode, AReverieTargetAndThePointedObjectTravelAndR2rCarriesNeither) {
  Episode reverie;
  reverie.id = "7_0_1";
  reverie.scan = "s";
  reverie.reference = {"a", "b"};
  reverie.task = Task::kReverie;
  reverie.target_object = 0;  // 0 is an object id like any other
  EpisodeResult result;
  result.episode = reverie;
  result.pointed_object = 0;
  const EpisodeResult back = from_proto(to_proto(result, 3));
  EXPECT_EQ(back.episode.task, Task::kReverie);
  EXPECT_EQ(back.episode.target_object, 0);
  ASSERT_TRUE(back.pointed_object.has_value());
  EXPECT_EQ(*back.pointed_object, 0);
  result.pointed_object.reset();
  EXPECT_FALSE(from_proto(to_proto(result, 3)).pointed_object.has_value());

  Episode r2r = reverie;
  r2r.task = Task::kR2R;
  r2r.target_object = -1;
  EXPECT_FALSE(to_proto(r2r).has_target_object());
  const Episode r2r_back = from_proto(to_proto(r2r));
  EXPECT_EQ(r2r_back.task, Task::kR2R);
  EXPECT_EQ(r2r_back.target_object, -1);
}

}  // namespace
}  // namespace travel::services
