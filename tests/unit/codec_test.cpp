// The service codec's matrices (one packed field of cells, checked on decode), the path
// features an alignment request carries instead of whole hypotheses, and hypotheses themselves.
#include <cmath>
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

TEST(CodecPathFeatures, AlignmentRequestCarriesWhatTheRankingReadsOfEachHypothesis) {
  const std::vector<Hypothesis> hypotheses{{"g1", 0.75, {"s", "a", "g1"}, -35.5, 0.0}, {"s", 0.0, {"s"}, 0.0, -2.5}};
  v1::AlignmentRequest request;
  to_proto(path_features(hypotheses), request.mutable_paths());
  v1::AlignmentRequest parsed;
  ASSERT_TRUE(parsed.ParseFromString(request.SerializeAsString()));
  const auto back = from_proto(parsed.paths());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].goal_score, 0.75);
  EXPECT_EQ(back[0].hops, 2);
  EXPECT_EQ(back[0].first_turn_deg, -35.5);
  EXPECT_EQ(back[1].hops, 0);
  EXPECT_EQ(back[1].rise, -2.5);
}

TEST(CodecHypotheses, MovingInAndOutOfAMessageGivesWhatCopyingGives) {
  const std::vector<Hypothesis> hypotheses{
      {"goal-a-0123456789abcdef0123456789", 0.75, {"start-0123456789abcdef0123456789", "goal-a-0123456789abcdef0123456789"}, -30.0, 0.5},
      {"s", 0.0, {"s"}, 0.0, 0.0},
      {"", -1.0, {}, 180.0, -2.25}};
  v1::PathsReply reply, moved_in;
  to_proto(hypotheses, reply.mutable_hypotheses());
  to_proto(std::vector<Hypothesis>(hypotheses), moved_in.mutable_hypotheses());
  EXPECT_EQ(moved_in.SerializeAsString(), reply.SerializeAsString());
  const std::vector<Hypothesis> copied = from_proto(reply.hypotheses());
  const std::vector<Hypothesis> moved = from_proto(std::move(*reply.mutable_hypotheses()));
  ASSERT_EQ(copied.size(), hypotheses.size());
  ASSERT_EQ(moved.size(), hypotheses.size());
  for (size_t h = 0; h < hypotheses.size(); ++h)
    for (const auto* decoded : {&copied[h], &moved[h]}) {
      EXPECT_EQ(decoded->goal, hypotheses[h].goal);
      EXPECT_EQ(decoded->goal_score, hypotheses[h].goal_score);
      EXPECT_EQ(decoded->path, hypotheses[h].path);
      EXPECT_EQ(decoded->first_turn_deg, hypotheses[h].first_turn_deg);
      EXPECT_EQ(decoded->rise, hypotheses[h].rise);
    }
}

}  // namespace
}  // namespace travel::services
