#pragma once
// One episode's life as a state machine with no I/O: it says which stage it needs next, and
// takes that stage's answer. The in-process mode answers each step by calling the stage
// function; the coordinator answers it through a stage service. Both therefore make the same
// requests and write the same result.
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/backends/backends.hpp"
#include "common/backends/object_pointer.hpp"
#include "common/domain/episode_result.hpp"
#include "common/env/world.hpp"
#include "common/pipeline/grounding_schedule.hpp"
#include "common/pipeline/ranking.hpp"
#include "common/pipeline/scoring.hpp"

namespace travel {

// What the retriever is asked for, and what it answers.
struct RetrievalAsk {
  int k = 0;                 // the best goals it returns
  bool node_scores = false;  // also every planning-map node's score, in map order (all_nodes)
  // With node scores: the room the instruction ends in ("" none), whose evidence at each node,
  // times the weight, is added to its score.
  std::string goal_room;
  double goal_room_weight = 0;
  // With node scores: the best this many nodes of each landmark but the last (waypoints).
  int waypoints = 0;
  // REVERIE: the object the instruction asks for ("" none): goals are retrieved for it, and the
  // pointer names the object it would choose at each planning-map node.
  std::string target;
  // With node scores and a target: each node's object evidence (PointedObject::score: its best
  // candidate's, 0 where it sees none), times this weight, is added to its score.
  double goal_object_weight = 0;
};
struct RetrievalAnswer {
  std::vector<ScoredNode> goals;  // best first, at most k
  std::vector<double> node_scores;
  // Landmark by landmark, best first, each node once (method.waypoints).
  std::vector<ViewpointId> waypoints;
  std::vector<PointedObject> pointed;  // with a target: per planning-map node that sees objects, in map order
};
// Step 2 as both modes run it; `pointer` is needed only when a target is asked for (without it
// nothing is pointed at).
RetrievalAnswer retrieve_goals(const Scene& scene, const Retriever& retriever, const RoomEvidence* rooms,
                               const ObjectPointer* pointer, const std::vector<std::string>& landmarks,
                               const RetrievalAsk& ask);

// What step 3 plans from: node scores under all_nodes, else the top_k goals.
struct PathsAsk {
  ViewpointId start;
  double heading = 0;
  std::vector<ScoredNode> goals;
  std::vector<double> node_scores;
  size_t landmark_count = 0;
  std::vector<ViewpointId> waypoints;  // with node scores (method.waypoints)
};
HypothesisPlan plan_paths(const NavGraph& map, const PathsAsk& ask, const MethodOptions& options);

// The last step as both modes run it (the evaluator service, or the in-process loop): the checks
// the in-process mode makes before its first stage come first, so an episode that fails them
// reads the same in both; then a failed or inconsistent result becomes the agent that never
// moved (failed_as_never_moved, keeping its usage), and a good one gets its metrics.
EpisodeResult evaluated_result(const World& world, const MethodOptions& options, EpisodeResult result);

class EpisodeFlow {
 public:
  enum class Step { kLandmarks, kRetrieval, kPaths, kGrounding, kRanking, kRating, kEvaluation };

  // `options` must outlive the flow.
  EpisodeFlow(Episode episode, const MethodOptions& options);

  Step step() const { return step_; }
  const Episode& episode() const { return result_.episode; }
  const std::vector<std::string>& landmarks() const { return result_.landmarks; }
  const EpisodeResult& result() const { return result_; }
  // The result to evaluate (step kEvaluation); the flow is spent.
  EpisodeResult take_result() { return std::move(result_); }

  // kLandmarks: the extractor's landmarks of episode().instruction.
  void take_landmarks(std::vector<std::string> landmarks);
  // kRetrieval.
  RetrievalAsk retrieval_ask() const;
  void take_retrieval(RetrievalAnswer answer);
  // kPaths.
  const PathsAsk& paths_ask() const { return paths_ask_; }
  void take_paths(HypothesisPlan plan);
  // kGrounding: the grounder's matrix (landmarks x nodes) for grounding_round().
  const std::vector<ViewpointId>& grounding_round() const { return round_; }
  void take_grounding(const GroundingMatrix& matrix);
  // kRanking: rank every hypothesis of schedule() (its paths and ranking matrices).
  const GroundingSchedule& schedule() const { return *schedule_; }
  // kRating: rate result().hypotheses.
  const std::vector<Hypothesis>& hypotheses() const { return result_.hypotheses; }
  // kRanking and kRating: a score per hypothesis and a choice per repeat; throws travel::Error
  // naming what does not fit.
  void take_ranking(Alignment ranking);

  // Model usage reported by a stage, added into the episode's.
  void add_usage(const EpisodeUsage& usage);
  // Any step: the episode ends in error.
  void fail(std::string why);

 private:
  void next_grounding_round();

  const MethodOptions* options_;
  EpisodeResult result_;
  Step step_ = Step::kLandmarks;
  PathsAsk paths_ask_;
  std::unique_ptr<GroundingSchedule> schedule_;
  std::vector<ViewpointId> round_;
  std::unordered_map<ViewpointId, int> pointed_;  // REVERIE: the pointer's object at each node
};

}  // namespace travel
