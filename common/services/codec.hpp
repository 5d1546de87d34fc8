#pragma once
// Domain types <-> their travel.v1 messages.
#include <string>
#include <string_view>
#include <vector>

#include "common/domain/episode_result.hpp"
#include "common/method/hypothesis_table.hpp"
#include "common/pipeline/grounding_schedule.hpp"
#include "travel/v1/pipeline.pb.h"

namespace travel::services {

v1::Episode to_proto(const Episode& episode);
Episode from_proto(const v1::Episode& message);

void to_proto(const std::vector<ScoredNode>& nodes, google::protobuf::RepeatedPtrField<v1::ScoredNode>* out);
std::vector<ScoredNode> from_proto(const google::protobuf::RepeatedPtrField<v1::ScoredNode>& nodes);

void to_proto(const std::vector<Hypothesis>& hypotheses, google::protobuf::RepeatedPtrField<v1::Hypothesis>* out);
std::vector<Hypothesis> from_proto(const google::protobuf::RepeatedPtrField<v1::Hypothesis>& hypotheses);
void to_proto(const HypothesisTable& table, v1::HypothesisTable* out);
// Moves the node ids out of the message; a table that is not one (HypothesisTable::problem)
// throws net::ServiceError(INVALID_ARGUMENT).
HypothesisTable from_proto(v1::HypothesisTable&& table);

// An AlignmentRequest's hypotheses: the schedule's table without node ids and its ranking_cells.
void to_proto(const GroundingSchedule& schedule, v1::AlignmentRequest* out);
// What rank_hypotheses reads of an AlignmentRequest: each hypothesis's path features and
// ranking matrix. Columns that disagree, paths that are empty or out of order, or a node
// column out of range throw net::ServiceError(INVALID_ARGUMENT) naming the field.
struct RankingInputs {
  std::vector<PathFeatures> paths;
  std::vector<GroundingMatrix> matrices;
};
RankingInputs from_proto(const v1::AlignmentRequest& request);

// A ragged matrix throws travel::Error; a message whose counts and cells disagree (or of more
// rows than any instruction has landmarks) throws net::ServiceError(INVALID_ARGUMENT).
void to_proto(const GroundingMatrix& matrix, v1::Matrix* out);
GroundingMatrix from_proto(const v1::Matrix& matrix);

void to_proto(const EpisodeUsage& usage, v1::EpisodeResult::Usage* out);
EpisodeUsage from_proto(const v1::EpisodeResult::Usage& message);

v1::EpisodeResult to_proto(const EpisodeResult& result, uint64_t sequence);
EpisodeResult from_proto(const v1::EpisodeResult& message);

template <typename T>
std::vector<T> to_vector(const google::protobuf::RepeatedField<T>& field) {
  return {field.begin(), field.end()};
}
inline std::vector<std::string> to_vector(const google::protobuf::RepeatedPtrField<std::string>& field) {
  return {field.begin(), field.end()};
}

// Parses `body` as a `Message`; throws net::ServiceError(INVALID_ARGUMENT) naming the message
// type when it does not parse.
template <typename Message>
Message parse_body(std::string_view body);

}  // namespace travel::services

#include "common/services/codec_parse.inl"
