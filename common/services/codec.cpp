#include "common/services/codec.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <vector>

#include "common/core/error.hpp"
#include "common/net/service_error.hpp"

namespace travel::services {

v1::Episode to_proto(const Episode& e) {
  v1::Episode m;
  m.set_id(e.id);
  m.set_scan(e.scan);
  m.set_path_id(e.path_id);
  m.set_instruction_index(e.instruction_index);
  m.set_instruction(e.instruction);
  m.set_heading(e.heading);
  for (const auto& vp : e.reference) m.add_reference(vp);
  m.set_reference_free(!e.has_reference);
  if (e.task == Task::kReverie) m.set_target_object(e.target_object);
  return m;
}

Episode from_proto(const v1::Episode& m) {
  Episode e;
  e.id = m.id();
  e.scan = m.scan();
  e.path_id = m.path_id();
  e.instruction_index = m.instruction_index();
  e.instruction = m.instruction();
  e.heading = m.heading();
  e.reference = to_vector(m.reference());
  e.has_reference = !m.reference_free();
  if (m.has_target_object()) {
    e.task = Task::kReverie;
    e.target_object = m.target_object();
  }
  return e;
}

void to_proto(const std::vector<ScoredNode>& nodes, google::protobuf::RepeatedPtrField<v1::ScoredNode>* out) {
  for (const auto& n : nodes) {
    auto* m = out->Add();
    m->set_id(n.id);
    m->set_score(n.score);
  }
}

std::vector<ScoredNode> from_proto(const google::protobuf::RepeatedPtrField<v1::ScoredNode>& nodes) {
  std::vector<ScoredNode> out;
  for (const auto& n : nodes) out.push_back({n.id(), n.score()});
  return out;
}

void to_proto(const std::vector<Hypothesis>& hypotheses, google::protobuf::RepeatedPtrField<v1::Hypothesis>* out) {
  for (const auto& h : hypotheses) {
    auto* m = out->Add();
    m->set_goal(h.goal);
    m->set_goal_score(h.goal_score);
    for (const auto& vp : h.path) m->add_path(vp);
    m->set_first_turn_deg(h.first_turn_deg);
    m->set_rise(h.rise);
    m->set_metres(h.metres);
    m->set_actions(h.actions);
  }
}

std::vector<Hypothesis> from_proto(const google::protobuf::RepeatedPtrField<v1::Hypothesis>& hypotheses) {
  std::vector<Hypothesis> out;
  for (const auto& h : hypotheses)
    out.push_back(
        {h.goal(), h.goal_score(), to_vector(h.path()), h.first_turn_deg(), h.rise(), h.metres(), h.actions()});
  return out;
}

namespace {

// The columns a HypothesisTable and an AlignmentRequest both carry, under the same names.
template <typename Message>
void add_path_columns(const HypothesisTable& table, Message* out) {
  out->mutable_path_nodes()->Add(table.path_nodes.begin(), table.path_nodes.end());
  out->mutable_path_ends()->Add(table.path_ends.begin(), table.path_ends.end());
  out->mutable_goal_scores()->Add(table.goal_scores.begin(), table.goal_scores.end());
  out->mutable_first_turn_deg()->Add(table.first_turn_deg.begin(), table.first_turn_deg.end());
  out->mutable_rise()->Add(table.rise.begin(), table.rise.end());
  out->mutable_metres()->Add(table.metres.begin(), table.metres.end());
  for (const auto& a : table.actions) out->add_actions(a);
}

}  // namespace

void to_proto(const HypothesisTable& table, v1::HypothesisTable* out) {
  out->mutable_nodes()->Reserve(static_cast<int>(table.nodes.size()));
  for (const auto& vp : table.nodes) out->add_nodes(vp);
  add_path_columns(table, out);
  out->mutable_goals()->Add(table.goals.begin(), table.goals.end());
}

HypothesisTable from_proto(v1::HypothesisTable&& m) {
  HypothesisTable t;
  t.nodes.reserve(static_cast<size_t>(m.nodes_size()));
  for (auto& vp : *m.mutable_nodes()) t.nodes.push_back(std::move(vp));
  t.path_nodes = to_vector(m.path_nodes());
  t.path_ends = to_vector(m.path_ends());
  t.goals = to_vector(m.goals());
  t.goal_scores = to_vector(m.goal_scores());
  t.first_turn_deg = to_vector(m.first_turn_deg());
  t.rise = to_vector(m.rise());
  t.metres = to_vector(m.metres());
  t.actions.reserve(static_cast<size_t>(m.actions_size()));
  for (auto& a : *m.mutable_actions()) t.actions.push_back(std::move(a));
  if (const auto problem = t.problem(); !problem.empty())
    throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "travel.v1.HypothesisTable: " + problem);
  return t;
}

void to_proto(const GroundingMatrix& matrix, v1::Matrix* out) {
  const size_t columns = matrix.empty() ? 0 : matrix.front().size();
  for (const auto& row : matrix)
    if (row.size() != columns) throw Error("a matrix to send has rows of " + std::to_string(columns) + " and " +
                                           std::to_string(row.size()) + " cells");
  out->set_row_count(static_cast<uint32_t>(matrix.size()));
  out->set_column_count(static_cast<uint32_t>(columns));
  out->mutable_cells()->Reserve(static_cast<int>(matrix.size() * columns));
  for (const auto& row : matrix) out->mutable_cells()->Add(row.begin(), row.end());
}

namespace {

void check_shape(const v1::Matrix& matrix) {
  // Landmarks are few; a matrix of more rows is garbage, however few its cells.
  constexpr uint32_t kMaxRows = 4096;
  const uint64_t rows = matrix.row_count(), columns = matrix.column_count();
  if (rows > kMaxRows)
    throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "travel.v1.Matrix: row_count " + std::to_string(rows) +
                                                                  " is more than " + std::to_string(kMaxRows));
  if (rows * columns != static_cast<uint64_t>(matrix.cells_size()))
    throw net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT,
                            "travel.v1.Matrix: " + std::to_string(rows) + " x " + std::to_string(columns) + " but " +
                                std::to_string(matrix.cells_size()) + " cells");
}

}  // namespace

GroundingMatrix from_proto(const v1::Matrix& matrix) {
  check_shape(matrix);
  const size_t rows = matrix.row_count(), columns = matrix.column_count();
  GroundingMatrix out(rows);
  for (size_t i = 0; i < rows; ++i)
    out[i].assign(matrix.cells().begin() + static_cast<ptrdiff_t>(i * columns),
                  matrix.cells().begin() + static_cast<ptrdiff_t>((i + 1) * columns));
  return out;
}

void to_proto(const GroundingSchedule& schedule, v1::AlignmentRequest* out) {
  const HypothesisTable& table = schedule.hypotheses();
  const std::vector<double> cells = schedule.ranking_cells();
  v1::Matrix* node_cells = out->mutable_node_cells();
  node_cells->set_row_count(static_cast<uint32_t>(schedule.landmarks()));
  node_cells->set_column_count(static_cast<uint32_t>(table.nodes.size()));
  node_cells->mutable_cells()->Add(cells.begin(), cells.end());
  add_path_columns(table, out);
}

RankingInputs from_proto(const v1::AlignmentRequest& m) {
  const auto invalid = [](const std::string& why) {
    return net::ServiceError(v1::STATUS_CODE_INVALID_ARGUMENT, "travel.v1.AlignmentRequest: " + why);
  };
  const int n = m.path_ends_size();
  if (m.goal_scores_size() != n || m.first_turn_deg_size() != n || m.rise_size() != n || m.metres_size() != n ||
      m.actions_size() != n)
    throw invalid(std::to_string(n) + " path_ends but " + std::to_string(m.goal_scores_size()) + " goal_scores, " +
                  std::to_string(m.first_turn_deg_size()) + " first_turn_deg, " + std::to_string(m.rise_size()) +
                  " rise, " + std::to_string(m.metres_size()) + " metres and " + std::to_string(m.actions_size()) +
                  " actions");
  check_shape(m.node_cells());
  const size_t rows = m.node_cells().row_count(), nodes = m.node_cells().column_count();
  const std::vector<int32_t> path_nodes = to_vector(m.path_nodes()), path_ends = to_vector(m.path_ends());
  if (const std::string problem = paths_problem(path_nodes, path_ends, nodes); !problem.empty())
    throw invalid(problem);
  RankingInputs in;
  in.paths.reserve(static_cast<size_t>(n));
  in.matrices.reserve(static_cast<size_t>(n));
  const auto& cells = m.node_cells().cells();
  for (int h = 0; h < n; ++h) {
    const size_t begin = h == 0 ? 0 : static_cast<size_t>(path_ends[h - 1]), end = static_cast<size_t>(path_ends[h]);
    in.paths.push_back(
        path_features(m.goal_scores(h), end - begin, m.first_turn_deg(h), m.rise(h), m.metres(h), m.actions(h)));
    GroundingMatrix& matrix = in.matrices.emplace_back(rows);
    for (size_t i = 0; i < rows; ++i) {
      matrix[i].reserve(end - begin);
      for (size_t j = begin; j < end; ++j) matrix[i].push_back(cells[static_cast<int>(i * nodes) + path_nodes[j]]);
    }
  }
  return in;
}

namespace {

// The ModelCalls field of each counter, by name (kCallCountFields names the proto's fields).
const std::vector<const google::protobuf::FieldDescriptor*>& model_calls_fields() {
  static const auto fields = [] {
    std::vector<const google::protobuf::FieldDescriptor*> out;
    for (const auto& f : model::kCallCountFields) {
      const auto* field = v1::EpisodeResult::ModelCalls::descriptor()->FindFieldByName(f.name);
      if (!field || field->cpp_type() != google::protobuf::FieldDescriptor::CPPTYPE_INT64)
        throw Error(std::string("travel.v1.EpisodeResult.ModelCalls has no int64 field ") + f.name);
      out.push_back(field);
    }
    return out;
  }();
  return fields;
}

}  // namespace

void to_proto(const EpisodeUsage& u, v1::EpisodeResult::Usage* usage) {
  const auto& fields = model_calls_fields();
  for (const auto& [stage, c] : u.stages) {
    auto& calls = (*usage->mutable_stages())[stage];
    const auto* reflection = calls.GetReflection();
    for (size_t i = 0; i < fields.size(); ++i)
      reflection->SetInt64(&calls, fields[i], c.*model::kCallCountFields[i].value);
  }
  usage->set_grounding_counted(u.grounding_counted);
  usage->set_grounding_nodes(u.grounding_nodes);
  usage->set_grounding_cells_naive(u.grounding_cells_naive);
}

EpisodeUsage from_proto(const v1::EpisodeResult::Usage& m) {
  const auto& fields = model_calls_fields();
  EpisodeUsage u;
  for (const auto& [stage, calls] : m.stages()) {
    auto& c = u.stages[stage];
    const auto* reflection = calls.GetReflection();
    for (size_t i = 0; i < fields.size(); ++i) c.*model::kCallCountFields[i].value = reflection->GetInt64(calls, fields[i]);
  }
  u.grounding_counted = m.grounding_counted();
  u.grounding_nodes = m.grounding_nodes();
  u.grounding_cells_naive = m.grounding_cells_naive();
  return u;
}

v1::EpisodeResult to_proto(const EpisodeResult& r, uint64_t sequence) {
  v1::EpisodeResult m;
  *m.mutable_episode() = to_proto(r.episode);
  m.set_sequence(sequence);
  for (const auto& l : r.landmarks) m.add_landmarks(l);
  to_proto(r.goals, m.mutable_goals());
  for (const auto& id : r.retrieved_last) m.add_retrieved_last(id);
  to_proto(r.hypotheses, m.mutable_hypotheses());
  for (const auto& g : r.grounding) to_proto(g, m.add_grounding());
  for (double s : r.scores) m.add_scores(s);
  for (int c : r.chosen) m.add_chosen(c);
  m.set_note(r.note);
  m.set_error(r.error);
  to_proto(r.usage, m.mutable_usage());
  if (r.pointed_object) m.set_pointed_object(*r.pointed_object);
  m.set_target(r.target);
  return m;
}

EpisodeResult from_proto(const v1::EpisodeResult& m) {
  EpisodeResult r;
  r.episode = from_proto(m.episode());
  r.landmarks = to_vector(m.landmarks());
  r.goals = from_proto(m.goals());
  r.retrieved_last = to_vector(m.retrieved_last());
  r.hypotheses = from_proto(m.hypotheses());
  for (const auto& g : m.grounding()) r.grounding.push_back(from_proto(g));
  r.scores = to_vector(m.scores());
  r.chosen = to_vector(m.chosen());
  r.note = m.note();
  r.error = m.error();
  r.usage = from_proto(m.usage());
  if (m.has_pointed_object()) r.pointed_object = m.pointed_object();
  r.target = m.target();
  return r;
}

}  // namespace travel::services
