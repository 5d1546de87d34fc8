#include "common/pipeline/episode_flow.hpp"

#include <algorithm>
#include <limits>
#include <unordered_set>

#include "common/core/error.hpp"
#include "common/method/object_target.hpp"
#include "common/method/room_cues.hpp"
#include "common/pipeline/planning.hpp"

namespace travel {

RetrievalAnswer retrieve_goals(const Scene& scene, const Retriever& retriever, const RoomEvidence* rooms,
                               const ObjectPointer* pointer, const std::vector<std::string>& landmarks,
                               const RetrievalAsk& ask) {
  RetrievalAnswer answer;
  // The retriever ranks by the last phrase: for an object goal, the target.
  std::vector<std::string> query = landmarks;
  if (!ask.target.empty()) {
    query.push_back(ask.target);
    if (pointer)
      answer.pointed = pointer->point(scene, ask.target, scene.planning_map().ids(), target_anchor(landmarks, ask.target));
  }
  if (!ask.node_scores) {
    answer.goals = retriever.retrieve(scene, query, ask.k);
    return answer;
  }
  answer.goals = retriever.retrieve(scene, query, std::numeric_limits<int>::max());
  answer.node_scores = node_scores(scene.planning_map(), answer.goals);
  if (!ask.goal_room.empty() && ask.goal_room_weight != 0) {
    if (!rooms) throw Error("a goal room was asked for without room evidence");
    rooms->add_to(scene, ask.goal_room, ask.goal_room_weight, answer.node_scores);
  }
  if (ask.goal_object_weight != 0) {
    if (!pointer) throw Error("object evidence for the goals was asked for without a pointer");
    // answer.pointed and node_scores are both in map order; pointed skips nodes that see nothing.
    const auto& ids = scene.planning_map().ids();
    size_t p = 0;
    for (size_t i = 0; i < ids.size() && p < answer.pointed.size(); ++i)
      if (answer.pointed[p].node == ids[i]) answer.node_scores[i] += ask.goal_object_weight * answer.pointed[p++].score;
  }
  answer.goals.resize(std::min(answer.goals.size(), static_cast<size_t>(std::max(0, ask.k))));
  // Each middle landmark's best nodes, asked as the landmark list up to it (the retriever ranks
  // for its last landmark).
  std::unordered_set<ViewpointId> seen;
  for (size_t i = 0; ask.waypoints > 0 && i + 1 < landmarks.size(); ++i) {
    const std::vector<std::string> up_to(landmarks.begin(), landmarks.begin() + static_cast<std::ptrdiff_t>(i + 1));
    for (ScoredNode& node : retriever.retrieve(scene, up_to, ask.waypoints))
      if (seen.insert(node.id).second) answer.waypoints.push_back(std::move(node.id));
  }
  return answer;
}

HypothesisPlan plan_paths(const NavGraph& map, const PathsAsk& ask, const MethodOptions& options) {
  if (!ask.node_scores.empty())
    return plan_stage(map, ask.start, ask.heading, ask.node_scores, options, ask.waypoints);
  return plan_stage(map, ask.start, ask.heading, ask.goals, ask.landmark_count, options);
}

namespace {

std::string inconsistency(const EpisodeResult& r, const MethodOptions& options) {
  if (r.chosen.size() != static_cast<size_t>(options.repeats))
    return "has " + std::to_string(r.chosen.size()) + " chosen paths for " + std::to_string(options.repeats) +
           " repeats";
  for (int c : r.chosen)
    if (c < -1 || c >= static_cast<int>(r.hypotheses.size()))
      return "chooses hypothesis " + std::to_string(c) + " of " + std::to_string(r.hypotheses.size());
  for (const auto& h : r.hypotheses)
    if (h.path.empty()) return "has a hypothesis with an empty path";
  return {};
}

}  // namespace

EpisodeResult evaluated_result(const World& world, const MethodOptions& options, EpisodeResult result) {
  const auto failure = [&](std::string why) {
    EpisodeResult failed = failed_as_never_moved(world, options, result.episode, std::move(why));
    failed.usage = result.usage;
    return failed;
  };
  try {
    const auto scene = world.scene(result.episode.scan);
    validate_episode(*scene, result.episode);
    if (!result.ok()) return failure(result.error);
    if (const std::string problem = inconsistency(result, options); !problem.empty())
      return failure("the result to evaluate " + problem);
    evaluate_episode(world, *scene, options, result);
    return result;
  } catch (const std::exception& e) {
    return failure(e.what());
  }
}

EpisodeFlow::EpisodeFlow(Episode episode, const MethodOptions& options) : options_(&options) {
  result_.episode = std::move(episode);
  if (result_.episode.reference.empty()) fail("episode " + result_.episode.id + " has no path");
}

void EpisodeFlow::take_landmarks(std::vector<std::string> landmarks) {
  result_.landmarks = std::move(landmarks);
  if (result_.episode.task == Task::kReverie) result_.target = target_object(result_.episode.instruction, result_.landmarks);
  step_ = Step::kRetrieval;
}

// The top_k goals the result writes and at least the kRetrievedLast it keeps for Table 1.
RetrievalAsk EpisodeFlow::retrieval_ask() const {
  RetrievalAsk ask;
  ask.k = std::max(options_->top_k, kRetrievedLast);
  ask.node_scores = options_->hypotheses == HypothesisMode::kAllNodes;
  if (ask.node_scores && options_->weights.goal_room != 0) {
    ask.goal_room = goal_room(result_.episode.instruction);
    ask.goal_room_weight = options_->weights.goal_room;
  }
  if (ask.node_scores) ask.waypoints = options_->waypoints;
  ask.target = result_.target;
  if (ask.node_scores && !ask.target.empty()) ask.goal_object_weight = options_->weights.goal_object;
  return ask;
}

void EpisodeFlow::take_retrieval(RetrievalAnswer answer) {
  for (const auto& p : answer.pointed) pointed_[p.node] = p.object;
  result_.retrieved_last = take_retrieved_last(answer.goals, *options_);
  const size_t written = std::min(answer.goals.size(), static_cast<size_t>(std::max(0, options_->top_k)));
  result_.goals.assign(answer.goals.begin(), answer.goals.begin() + static_cast<std::ptrdiff_t>(written));
  paths_ask_.start = result_.episode.reference.front();
  paths_ask_.heading = result_.episode.heading;
  paths_ask_.landmark_count = result_.landmarks.size();
  if (options_->hypotheses == HypothesisMode::kAllNodes) {
    paths_ask_.node_scores = std::move(answer.node_scores);
    paths_ask_.waypoints = std::move(answer.waypoints);
  } else
    paths_ask_.goals = std::move(answer.goals);  // cut to top_k by take_retrieved_last
  step_ = Step::kPaths;
}

// The hypotheses stay a table in the schedule while the episode is grounded and ranked; only
// the written ones become Hypothesis values.
void EpisodeFlow::take_paths(HypothesisPlan plan) {
  paths_ask_ = {};
  result_.note = std::move(plan.problem);
  if (plan.kept_short) result_.note = kKeptShortNote;
  if (options_->ranking == Ranking::kRating) {
    result_.hypotheses = plan.table.hypotheses();
    step_ = Step::kRating;
    return;
  }
  schedule_ = std::make_unique<GroundingSchedule>(std::move(plan.table), result_.landmarks.size(),
                                                  result_.episode.instruction, *options_);
  next_grounding_round();
}

void EpisodeFlow::next_grounding_round() {
  round_ = schedule_->next_round();
  if (!round_.empty()) {
    step_ = Step::kGrounding;
    return;
  }
  result_.count_grounding(schedule_->grounded().size(), schedule_->hypotheses().path_nodes.size());
  step_ = Step::kRanking;
}

void EpisodeFlow::take_grounding(const GroundingMatrix& matrix) {
  schedule_->record(round_, matrix);
  next_grounding_round();
}

void EpisodeFlow::take_ranking(Alignment ranking) {
  const size_t hypotheses = step_ == Step::kRating ? result_.hypotheses.size() : schedule_->hypotheses().size();
  if (ranking.scores.size() != hypotheses)
    throw Error(std::to_string(ranking.scores.size()) + " scores for " + std::to_string(hypotheses) + " hypotheses");
  if (ranking.chosen.size() != static_cast<size_t>(options_->repeats))
    throw Error(std::to_string(ranking.chosen.size()) + " choices for " + std::to_string(options_->repeats) +
                " repeats");
  for (int c : ranking.chosen)
    if (c < -1 || c >= static_cast<int>(hypotheses)) throw Error("choice " + std::to_string(c) + " out of range");
  result_.scores = std::move(ranking.scores);
  result_.chosen = std::move(ranking.chosen);
  if (step_ == Step::kRating)
    keep_written_hypotheses(result_, *options_);
  else
    result_.grounding =
        schedule_->result_matrices(keep_written_hypotheses(result_, schedule_->hypotheses(), *options_));
  if (result_.episode.task == Task::kReverie) {  // the pointer's object at the first repeat's stop
    const auto found = pointed_.find(result_.chosen_path(0).back());
    if (found != pointed_.end()) result_.pointed_object = found->second;
  }
  step_ = Step::kEvaluation;
}

void EpisodeFlow::add_usage(const EpisodeUsage& usage) {
  for (const auto& [stage, counts] : usage.stages) result_.usage.stages[stage] += counts;
}

void EpisodeFlow::fail(std::string why) {
  result_.error = std::move(why);
  step_ = Step::kEvaluation;
}

}  // namespace travel
