// The retrieval and paths handlers under all_nodes: node scores in map order instead of a
// list of every scored node, the same hypotheses either way, a count that does not fit the
// map refused naming the message.
#include <filesystem>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include <tuple>

#include "common/config/config.hpp"
#include "common/net/service_error.hpp"
#include "common/services/codec.hpp"
#include "common/services/stage_handlers.hpp"
#include "common/backends/backend_factory.hpp"
#include "common/text/glove.hpp"
#include "tests/support/demo_world.hpp"

namespace travel::services {
namespace {

namespace fs = std::filesystem;

class AllNodesHandlers : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const auto why = testing::demo_world_missing(); !why.empty()) GTEST_SKIP() << why;
    const fs::path demo = testing::demo_root();
    config_ = load_config(fs::path(TRAVEL_SOURCE_DIR) / "configs" / "local.yaml");
    if (!fs::exists(text::default_word_vectors_path()))
      GTEST_SKIP() << "no GloVe vectors at " << text::default_word_vectors_path() << " (run setup.sh)";
    config_.data_root = demo;
    world_.emplace(DataRoot(demo), MapKind::kConnectivity);
    backends_ = make_backends(config_, {.landmarks = false, .retrieval = true, .grounding = false, .rating = false});
  }

  v1::RetrievalReply retrieve(bool node_scores, int k, const std::string& goal_room = "",
                              double weight = 1.0) const {
    v1::RetrievalRequest request;
    request.set_scan("demo_house");
    request.add_landmarks("bathroom sink");
    request.set_k(k);
    request.set_node_scores(node_scores);
    request.set_goal_room(goal_room);
    request.set_goal_room_weight(goal_room.empty() ? 0.0 : weight);
    v1::RetrievalReply reply;
    EXPECT_TRUE(reply.ParseFromString(retrieval_handler(*world_, *backends_.retriever, *backends_.rooms, backends_.pointer.get())(request.SerializeAsString())));
    return reply;
  }

  v1::PathsRequest paths_request() const {
    v1::PathsRequest request;
    request.set_scan("demo_house");
    request.set_start("bed_1");
    request.set_heading(1.5708);
    return request;
  }

  Config config_;
  std::optional<World> world_;
  BackendSet backends_;
};

TEST_F(AllNodesHandlers, NodeScoresPlanTheSameHypothesesAsEveryScoredNode) {
  const v1::RetrievalReply dense = retrieve(true, 3);
  const v1::RetrievalReply all = retrieve(false, std::numeric_limits<int>::max());
  const auto& map = world_->scene("demo_house")->planning_map();
  ASSERT_EQ(dense.node_scores_size(), map.size());
  ASSERT_EQ(dense.goals_size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(dense.goals(i).id(), all.goals(i).id());
  for (const auto& goal : all.goals()) EXPECT_EQ(dense.node_scores(map.index_of(goal.id())), goal.score()) << goal.id();

  MethodOptions method = config_.method;
  v1::PathsRequest by_scores = paths_request(), by_goals = paths_request();
  *by_scores.mutable_node_scores() = dense.node_scores();
  *by_goals.mutable_goals() = all.goals();
  v1::PathsReply a, b;
  ASSERT_TRUE(a.ParseFromString(paths_handler(*world_, method)(by_scores.SerializeAsString())));
  ASSERT_TRUE(b.ParseFromString(paths_handler(*world_, method)(by_goals.SerializeAsString())));
  EXPECT_GT(a.hypotheses().path_ends_size(), 3);
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
}

TEST_F(AllNodesHandlers, TheGoalRoomRaisesTheNodesWhoseCaptionsShowIt) {
  const v1::RetrievalReply plain = retrieve(true, 3), kitchen = retrieve(true, 3, "kitchen");
  const auto& map = world_->scene("demo_house")->planning_map();
  ASSERT_EQ(kitchen.node_scores_size(), map.size());
  const auto at = [&map](const v1::RetrievalReply& reply, const std::string& id) {
    return reply.node_scores(map.index_of(id));
  };
  EXPECT_GT(at(kitchen, "kitchen_1"), at(plain, "kitchen_1"));
  EXPECT_EQ(at(kitchen, "bed_1"), at(plain, "bed_1")) << "no kitchen in a bedroom's captions";
  for (int i = 0; i < 3; ++i) EXPECT_EQ(kitchen.goals(i).id(), plain.goals(i).id()) << "the retriever's goals stay";
}

TEST_F(AllNodesHandlers, AGoalRoomThatCannotApplyIsRefused) {
  for (const auto& [node_scores, room, weight, expected] :
       {std::tuple{false, "kitchen", 1.0, "needs node_scores"}, std::tuple{true, "ballroom", 1.0, "RetrievalRequest.goal_room"},
        std::tuple{true, "kitchen", std::numeric_limits<double>::quiet_NaN(), "goal_room_weight"}}) {
    try {
      (void)retrieve(node_scores, 3, room, weight);
      ADD_FAILURE() << room << " was retrieved";
    } catch (const net::ServiceError& e) {
      EXPECT_EQ(e.code(), v1::STATUS_CODE_INVALID_ARGUMENT);
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

TEST_F(AllNodesHandlers, TheGoalObjectAddsEachNodesObjectEvidence) {
  const auto ask = [this](const std::string& target, double weight, bool node_scores = true) {
    v1::RetrievalRequest request;
    request.set_scan("demo_house");
    request.add_landmarks("bathroom");
    request.set_k(3);
    request.set_node_scores(node_scores);
    request.set_target(target);
    request.set_goal_object_weight(weight);
    v1::RetrievalReply reply;
    EXPECT_TRUE(reply.ParseFromString(retrieval_handler(*world_, *backends_.retriever, *backends_.rooms, backends_.pointer.get())(request.SerializeAsString())));
    return reply;
  };
  const auto scene = world_->scene("demo_house");
  const auto& map = scene->planning_map();
  const v1::RetrievalReply plain = ask("sink", 0), weighted = ask("sink", 2.5);
  ASSERT_EQ(weighted.node_scores_size(), map.size());
  const auto pointed = backends_.pointer->point(*scene, "sink", map.ids());
  ASSERT_FALSE(pointed.empty());
  size_t raised = 0;
  for (const auto& p : pointed) {
    const int i = static_cast<int>(map.index_of(p.node));
    EXPECT_DOUBLE_EQ(weighted.node_scores(i), plain.node_scores(i) + 2.5 * p.score) << p.node;
    raised += p.score > 0;
  }
  EXPECT_GT(raised, 0u);
  ASSERT_EQ(weighted.pointed_size(), static_cast<int>(pointed.size()));
  for (int i = 0; i < weighted.pointed_size(); ++i) EXPECT_EQ(weighted.pointed(i).object(), pointed[static_cast<size_t>(i)].object);
  for (const auto& [target, weight, node_scores, expected] :
       {std::tuple{std::string(), 1.0, true, "needs node_scores and a target"},
        std::tuple{std::string("sink"), 1.0, false, "needs node_scores and a target"},
        std::tuple{std::string("sink"), std::numeric_limits<double>::quiet_NaN(), true, "goal_object_weight"}}) {
    try {
      (void)ask(target, weight, node_scores);
      ADD_FAILURE() << target << " was retrieved";
    } catch (const net::ServiceError& e) {
      EXPECT_EQ(e.code(), v1::STATUS_CODE_INVALID_ARGUMENT);
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

TEST_F(AllNodesHandlers, NodeScoresToATopKWorkerAreRefused) {
  v1::PathsRequest request = paths_request();
  *request.mutable_node_scores() = retrieve(true, 3).node_scores();
  MethodOptions top_k = config_.method;
  top_k.hypotheses = HypothesisMode::kTopK;
  try {
    (void)paths_handler(*world_, top_k)(request.SerializeAsString());
    FAIL() << "node scores were planned as top_k";
  } catch (const net::ServiceError& e) {
    EXPECT_EQ(e.code(), v1::STATUS_CODE_INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.what()).find("top_k"), std::string::npos) << e.what();
  }
}

TEST_F(AllNodesHandlers, NodeScoresThatDoNotFitTheMapAreRefused) {
  v1::PathsRequest request = paths_request();
  request.add_node_scores(0.5);
  try {
    (void)paths_handler(*world_, config_.method)(request.SerializeAsString());
    FAIL() << "one score for the whole map was accepted";
  } catch (const net::ServiceError& e) {
    EXPECT_EQ(e.code(), v1::STATUS_CODE_INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.what()).find("PathsRequest"), std::string::npos) << e.what();
  }
}

TEST_F(AllNodesHandlers, WaypointsAreRetrievedAndPlannedThrough) {
  v1::RetrievalRequest request;
  request.set_scan("demo_house");
  request.add_landmarks("hallway");
  request.add_landmarks("bathroom sink");
  request.set_k(3);
  request.set_node_scores(true);
  request.set_waypoints(2);
  v1::RetrievalReply reply;
  ASSERT_TRUE(reply.ParseFromString(
      retrieval_handler(*world_, *backends_.retriever, *backends_.rooms, backends_.pointer.get())(request.SerializeAsString())));
  // The hallway's two best nodes, as the retriever ranks them for the hallway alone.
  const auto hallway = backends_.retriever->retrieve(*world_->scene("demo_house"), {"hallway"}, 2);
  ASSERT_EQ(reply.waypoints_size(), 2);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(reply.waypoints(i), hallway[static_cast<size_t>(i)].id);

  v1::PathsRequest plain = paths_request();
  *plain.mutable_node_scores() = reply.node_scores();
  v1::PathsRequest through = plain;
  *through.mutable_waypoints() = reply.waypoints();
  v1::PathsReply a, b;
  ASSERT_TRUE(a.ParseFromString(paths_handler(*world_, config_.method)(plain.SerializeAsString())));
  ASSERT_TRUE(b.ParseFromString(paths_handler(*world_, config_.method)(through.SerializeAsString())));
  EXPECT_GT(b.hypotheses().path_ends_size(), a.hypotheses().path_ends_size());

  through.add_waypoints("nowhere");
  try {
    (void)paths_handler(*world_, config_.method)(through.SerializeAsString());
    FAIL() << "a waypoint off the map was planned through";
  } catch (const net::ServiceError& e) {
    EXPECT_EQ(e.code(), v1::STATUS_CODE_INVALID_ARGUMENT);
    EXPECT_NE(std::string(e.what()).find("waypoint 'nowhere'"), std::string::npos) << e.what();
  }
  request.set_node_scores(false);
  try {
    (void)retrieval_handler(*world_, *backends_.retriever, *backends_.rooms, backends_.pointer.get())(request.SerializeAsString());
    FAIL() << "waypoints without node scores were retrieved";
  } catch (const net::ServiceError& e) {
    EXPECT_NE(std::string(e.what()).find("waypoints needs node_scores"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace travel::services
