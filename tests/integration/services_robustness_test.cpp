// Bad input to the service pipeline: malformed frames sent to the broker, to the coordinator's
// ROUTER and, through the broker, to every stage worker and the evaluator are rejected with a
// logged reason and every process keeps serving; the client's exit status tells an unreachable
// coordinator (2) from episodes that ended in error (1); the launcher refuses bad arguments.
// Frame limits: an oversized frame to the coordinator costs its sender the connection, a
// client over its window is told so, and a result whose sizes do not add up becomes an error
// record at the evaluator; none of it stops a run.
#include <gtest/gtest.h>

#include <signal.h>

#include <cstring>

#include <fstream>
#include <map>
#include <optional>
#include <thread>
#include <nlohmann/json.hpp>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "common/net/client.hpp"
#include "common/net/mdp.hpp"
#include "tests/support/service_processes.hpp"
#include "travel/v1/pipeline.pb.h"
#include "travel/v1/run.pb.h"

namespace travel::testing {
namespace {

using namespace std::chrono_literals;

void send_frames(zmq::socket_t& socket, const std::vector<std::string>& frames) {
  std::vector<zmq::const_buffer> buffers;
  for (const auto& f : frames) buffers.push_back(zmq::buffer(f));
  ASSERT_TRUE(zmq::send_multipart(socket, buffers));
}

bool wait_for_log(const LaunchedServices& services, const std::string& process, const std::string& text) {
  for (int i = 0; i < 100; ++i) {
    if (services.log(process).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

// The demo world's 15 episodes submitted afterwards all finish, and the launcher restarted nothing.
void expect_whole_run_without_restarts(LaunchedServices& services, const std::filesystem::path& world, const TempDir& dir) {
  const auto result = run_travel({"submit", "--coordinator", services.coordinator, "--data", world.string(), "--out",
                                  dir.file("out"), "--timeout-s", "60"},
                                 dir.file("submit.stderr"));
  EXPECT_EQ(result.status, 0) << result.stderr;
  EXPECT_NE(result.stdout.find("15 episodes (0 errors)"), std::string::npos) << result.stdout;
  EXPECT_EQ(services.stop(), 0);
  EXPECT_EQ(read_text_file(services.launcher_log).find("restart #"), std::string::npos);
}

TEST(ServicesRobustness, MalformedFramesAreRejectedAndEveryProcessKeepsServing) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  TempDir dir;
  const auto world = make_demo_world(dir);
  auto services = launch_services(dir, write_services_config(dir, {.data_root = world, .workers = "{grounding: 1}"}));
  ASSERT_FALSE(services.broker.empty());
  zmq::context_t context;

  // The broker: frames that are no MDP message at all, and an unknown worker command.
  zmq::socket_t to_broker(context, zmq::socket_type::dealer);
  to_broker.set(zmq::sockopt::linger, 0);
  to_broker.connect(services.broker);
  send_frames(to_broker, {"garbage"});
  send_frames(to_broker, {"", "NOTMDP", "\x01", "x"});
  send_frames(to_broker, {"", "MDPW02", "\x09"});
  EXPECT_TRUE(wait_for_log(services, "broker", "malformed message from peer")) << services.log("broker");

  // The coordinator's ROUTER: a message of two frames, and a body that is no ClientMessage.
  zmq::socket_t to_coordinator(context, zmq::socket_type::dealer);
  to_coordinator.set(zmq::sockopt::linger, 0);
  to_coordinator.connect(services.coordinator);
  send_frames(to_coordinator, {"one", "two"});
  send_frames(to_coordinator, {"\xff\xff\xff\xff not protobuf"});
  zmq::pollitem_t item{to_coordinator.handle(), 0, ZMQ_POLLIN, 0};
  ASSERT_EQ(zmq::poll(&item, 1, 10s), 1) << "the coordinator did not answer the bad body";
  zmq::message_t reply;
  ASSERT_TRUE(to_coordinator.recv(reply));
  v1::CoordinatorMessage answer;
  ASSERT_TRUE(answer.ParseFromArray(reply.data(), static_cast<int>(reply.size())));
  EXPECT_TRUE(answer.has_rejected());
  EXPECT_TRUE(wait_for_log(services, "coordinator", "instead of identity + body")) << services.log("coordinator");
  EXPECT_TRUE(wait_for_log(services, "coordinator", "does not parse")) << services.log("coordinator");

  // Every stage worker and the evaluator, through the broker: a body that does not parse, refused
  // and logged naming the message it is not (the rating worker: MalformedFramesToTheRatingWorker).
  net::Client client(context, net::ClientOptions{.broker_endpoint = services.broker, .retry = {5000ms, 1}});
  const std::string garbage = "\xff\xff\xff\xff not protobuf";
  for (const auto& [service, message] : std::vector<std::pair<std::string, std::string>>{
           {"landmarks", "LandmarksRequest"}, {"retrieval", "RetrievalRequest"}, {"paths", "PathsRequest"},
           {"grounding", "GroundingRequest"}, {"alignment", "AlignmentRequest"}, {"evaluator", "EvaluatorMessage"}}) {
    const auto answer = client.request(service, garbage);
    EXPECT_FALSE(answer.ok()) << service;
    EXPECT_EQ(answer.status.code(), v1::STATUS_CODE_INVALID_ARGUMENT) << service << ": " << answer.status.message();
    const std::string refusal = "travel.v1." + message + ": body of " + std::to_string(garbage.size()) + " bytes does not parse";
    EXPECT_NE(answer.status.message().find(refusal), std::string::npos) << service << ": " << answer.status.message();
    const std::string log = service == "evaluator" ? "evaluator" : service + "-0";
    EXPECT_TRUE(wait_for_log(services, log, "worker '" + service + "': request ")) << services.log(log);
    EXPECT_TRUE(wait_for_log(services, log, "failed: ")) << services.log(log);
    EXPECT_TRUE(wait_for_log(services, log, refusal)) << service << " did not log the refusal by name:\n" << services.log(log);
  }

  // All of them still serve a whole run, and none was restarted.
  expect_whole_run_without_restarts(services, world, dir);
}

// travel-rating (only started where method.ranking is rating, so not by the test above): on its
// own broker, a body that does not parse and a RatingRequest of a scan the data root lacks are
// refused naming what is wrong, logged so, and it keeps serving.
TEST(ServicesRobustness, MalformedFramesToTheRatingWorkerAreRefusedByName) {
  TempDir dir;
  const auto world = make_demo_world(dir);
  auto broker = start_broker(dir.file("broker.log"));
  std::filesystem::create_directories(dir.path() / "images");
  // Nothing answers on the model server's port: no request here gets as far as a model call.
  const auto config = dir.write(
      "rating.yaml", "data_root: " + world.string() + "\nsplit: val_seen\nmethod: {ranking: rating}\nbackends:\n"
                     "  rating: {kind: vlm, base_url: http://127.0.0.1:9/v1, model: none, image_root: " +
                         dir.file("images") + "}\nservices:\n  heartbeat_ms: 200\n");
  auto rating = ChildProcess::spawn(bin_path("travel-rating"), {"--config", config.string(), "--broker", broker.endpoint},
                                    {dir.file("rating.log")});
  ASSERT_EQ(rating.read_line(30s).value_or(""), "started rating") << read_text_file(dir.file("rating.log"));
  zmq::context_t context;
  net::Client client(context, net::ClientOptions{.broker_endpoint = broker.endpoint, .retry = {5000ms, 1}});
  const auto logged = [&](const std::string& text) {
    for (int i = 0; i < 100; ++i) {
      if (read_text_file(dir.file("rating.log")).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(50ms);
    }
    return false;
  };
  const std::string garbage = "\xff\xff\xff\xff not protobuf";
  const auto answer = client.request("rating", garbage);
  EXPECT_EQ(answer.status.code(), v1::STATUS_CODE_INVALID_ARGUMENT) << answer.status.message();
  const std::string refusal = "travel.v1.RatingRequest: body of " + std::to_string(garbage.size()) + " bytes does not parse";
  EXPECT_NE(answer.status.message().find(refusal), std::string::npos) << answer.status.message();
  EXPECT_TRUE(logged("worker 'rating': request ")) << read_text_file(dir.file("rating.log"));
  EXPECT_TRUE(logged(refusal)) << read_text_file(dir.file("rating.log"));
  // Well formed, but of a scan that is not there.
  v1::RatingRequest nowhere;
  nowhere.set_scan("no_such_scan");
  const auto refused = client.request("rating", nowhere.SerializeAsString());
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.status.message().find("no_such_scan"), std::string::npos) << refused.status.message();
  EXPECT_TRUE(rating.running()) << read_text_file(dir.file("rating.log"));
  rating.signal(SIGTERM);
  EXPECT_EQ(rating.wait(10s), 0) << read_text_file(dir.file("rating.log"));
  EXPECT_NE(read_text_file(dir.file("rating.log")).find("(2 failed)"), std::string::npos)
      << read_text_file(dir.file("rating.log"));
}

v1::CoordinatorMessage receive_from(zmq::socket_t& socket) {
  zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
  if (zmq::poll(&item, 1, std::chrono::seconds(20)) != 1) throw std::runtime_error("the coordinator did not answer");
  zmq::message_t reply;
  if (!socket.recv(reply)) throw std::runtime_error("receive failed");
  v1::CoordinatorMessage answer;
  if (!answer.ParseFromArray(reply.data(), static_cast<int>(reply.size()))) throw std::runtime_error("no CoordinatorMessage");
  return answer;
}

TEST(ServicesRobustness, FramesOverTheLimitsCostTheSenderNotTheRun) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  TempDir dir;
  const auto world = make_demo_world(dir);
  auto services = launch_services(dir, write_services_config(dir, {.data_root = world, .window = 2}));
  zmq::context_t context;

  // A frame one byte over ZMQ_MAXMSGSIZE: the coordinator's ZeroMQ drops that sender's
  // connection (seen from the sender: its socket monitor reports the disconnect) rather than
  // reading the frame into memory.
  zmq::socket_t big(context, zmq::socket_type::dealer);
  big.set(zmq::sockopt::linger, 0);
  ASSERT_EQ(zmq_socket_monitor(big.handle(), "inproc://oversized-sender", ZMQ_EVENT_DISCONNECTED), 0);
  zmq::socket_t monitor(context, zmq::socket_type::pair);
  monitor.connect("inproc://oversized-sender");
  big.connect(services.coordinator);
  std::string oversized(static_cast<size_t>(net::mdp::kDefaultMaxMessageSize) + 1, 'x');
  ASSERT_TRUE(big.send(zmq::buffer(oversized), zmq::send_flags::none));
  oversized.clear();
  oversized.shrink_to_fit();
  zmq::pollitem_t disconnected{monitor.handle(), 0, ZMQ_POLLIN, 0};
  ASSERT_EQ(zmq::poll(&disconnected, 1, 20s), 1) << "the coordinator kept the connection of an oversized frame's sender";
  zmq::message_t event;
  ASSERT_TRUE(monitor.recv(event));
  uint16_t event_id = 0;
  std::memcpy(&event_id, event.data(), sizeof event_id);
  EXPECT_EQ(event_id, ZMQ_EVENT_DISCONNECTED);

  // A client that sends more than its window of unfinished episodes is told so, the rest dropped.
  zmq::socket_t greedy(context, zmq::socket_type::dealer);
  greedy.set(zmq::sockopt::linger, 0);
  greedy.connect(services.coordinator);
  v1::ClientMessage open;
  open.mutable_open_run()->set_run_id("greedy");
  open.mutable_open_run()->set_out_dir(dir.file("greedy"));
  ASSERT_TRUE(greedy.send(zmq::buffer(open.SerializeAsString()), zmq::send_flags::none));
  ASSERT_TRUE(receive_from(greedy).has_run_accepted());
  v1::ClientMessage batch;
  batch.mutable_episodes()->set_run_id("greedy");
  batch.mutable_episodes()->set_first_sequence(0);
  for (int i = 0; i < 5; ++i) {
    auto* e = batch.mutable_episodes()->add_episodes();
    e->set_id("no-such-" + std::to_string(i));
    e->set_scan("nowhere");
    e->add_reference("nowhere-start");  // an episode without one is refused before the window is counted
  }
  ASSERT_TRUE(greedy.send(zmq::buffer(batch.SerializeAsString()), zmq::send_flags::none));
  // Within the next few messages (EpisodeDone of what was taken may come first), a Rejected saying `why`.
  const auto rejected_saying = [&](const std::string& why) {
    for (int i = 0; i < 4; ++i) {
      const auto answer = receive_from(greedy);
      if (answer.has_rejected() && answer.rejected().message().find(why) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(rejected_saying("3 episodes beyond the window of 2"));

  // An episode without a reference path (reference[0] is the start) is refused, naming it.
  v1::ClientMessage pathless;
  pathless.mutable_episodes()->set_run_id("greedy");
  pathless.mutable_episodes()->set_first_sequence(100);
  pathless.mutable_episodes()->add_episodes()->set_id("pathless-0");
  ASSERT_TRUE(greedy.send(zmq::buffer(pathless.SerializeAsString()), zmq::send_flags::none));
  EXPECT_TRUE(rejected_saying("episode 'pathless-0' of run 'greedy' has no reference path"));

  // The evaluator, through the broker: a result whose choices point past its hypotheses, and
  // one with fewer choices than repeats, become error records saying so.
  net::Client client(context, net::ClientOptions{.broker_endpoint = services.broker, .retry = {5000ms, 1}});
  v1::EvaluatorMessage open_run;
  open_run.mutable_open_run()->set_run_id("rogue");
  open_run.mutable_open_run()->set_out_dir(dir.file("rogue"));
  ASSERT_TRUE(client.request("evaluator", open_run.SerializeAsString()).ok());
  const auto demo = nlohmann::json::parse(read_text_file((world / "r2r" / "R2R_val_seen.json").string()))[0];
  for (const auto& chosen : std::vector<std::vector<int>>{{7, 7, 7}, {-1}}) {
    v1::EvaluatorMessage result;
    result.set_run_id("rogue");
    auto* r = result.mutable_result();
    r->set_sequence(chosen.size());
    r->mutable_episode()->set_id("rogue-" + std::to_string(chosen.size()));
    r->mutable_episode()->set_scan(demo["scan"].get<std::string>());
    for (const auto& vp : demo["path"]) r->mutable_episode()->add_reference(vp.get<std::string>());
    r->mutable_episode()->set_instruction("walk");
    for (int c : chosen) r->add_chosen(c);
    const auto answer = client.request("evaluator", result.SerializeAsString());
    ASSERT_TRUE(answer.ok()) << answer.status.message();
    v1::EvaluatorReply reply;
    ASSERT_TRUE(reply.ParseFromString(answer.body));
    EXPECT_EQ(reply.status().code(), v1::STATUS_CODE_OK) << reply.status().message();
    EXPECT_NE(reply.episode_error().find(chosen.size() == 3 ? "chooses hypothesis 7 of 0" : "1 chosen paths for 3 repeats"),
              std::string::npos)
        << reply.episode_error();
  }
  v1::EvaluatorMessage close;
  close.mutable_close_run()->set_run_id("rogue");
  close.mutable_close_run()->set_episodes(2);
  ASSERT_TRUE(client.request("evaluator", close.SerializeAsString()).ok());
  EXPECT_EQ(read_lines(dir.path() / "rogue" / "episodes.jsonl").size(), 2u);

  // The run afterwards is whole, and nothing was restarted.
  expect_whole_run_without_restarts(services, world, dir);
}

// One episode id at two positions of a run (a client that sent it twice): the second is not run
// but ends as an error record naming the id and the first position; the run is whole.
TEST(ServicesRobustness, AnEpisodeIdSubmittedTwiceToARunEndsAsAnErrorRecordNotASecondRun) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  TempDir dir;
  const auto world = make_demo_world(dir);
  auto services = launch_services(dir, write_services_config(dir, {.data_root = world, .workers = "{grounding: 1}"}));
  zmq::context_t context;
  zmq::socket_t client(context, zmq::socket_type::dealer);
  client.set(zmq::sockopt::linger, 0);
  client.connect(services.coordinator);
  v1::ClientMessage open;
  open.mutable_open_run()->set_run_id("twice");
  open.mutable_open_run()->set_out_dir(dir.file("twice"));
  ASSERT_TRUE(client.send(zmq::buffer(open.SerializeAsString()), zmq::send_flags::none));
  ASSERT_TRUE(receive_from(client).has_run_accepted());
  const auto demo = nlohmann::json::parse(read_text_file((world / "r2r" / "R2R_val_seen.json").string()));
  v1::ClientMessage batch;
  batch.mutable_episodes()->set_run_id("twice");
  batch.mutable_episodes()->set_first_sequence(0);
  for (const int entry : {0, 1, 0}) {  // the third is the first again
    auto* e = batch.mutable_episodes()->add_episodes();
    e->set_id(std::to_string(demo[entry]["path_id"].get<int>()) + "_0");
    e->set_scan(demo[entry]["scan"].get<std::string>());
    e->set_path_id(demo[entry]["path_id"].get<int>());
    e->set_instruction(demo[entry]["instructions"][0].get<std::string>());
    e->set_heading(demo[entry].value("heading", 0.0));
    for (const auto& vp : demo[entry]["path"]) e->add_reference(vp.get<std::string>());
  }
  const std::string twice = batch.episodes().episodes(0).id();
  ASSERT_TRUE(client.send(zmq::buffer(batch.SerializeAsString()), zmq::send_flags::none));
  v1::ClientMessage close;
  close.mutable_close_run()->set_run_id("twice");
  close.mutable_close_run()->set_episodes(3);
  ASSERT_TRUE(client.send(zmq::buffer(close.SerializeAsString()), zmq::send_flags::none));
  std::map<uint64_t, std::string> errors;
  std::optional<v1::RunFinished> finished;
  while (!finished) {
    const auto answer = receive_from(client);
    ASSERT_FALSE(answer.has_rejected()) << answer.rejected().message();
    if (answer.has_episode_done()) {
      EXPECT_FALSE(errors.contains(answer.episode_done().sequence())) << "answered twice";
      errors[answer.episode_done().sequence()] = answer.episode_done().error();
    }
    if (answer.has_run_finished()) finished = answer.run_finished();
  }
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0], "");
  EXPECT_EQ(errors[1], "");
  EXPECT_EQ(errors[2], "episode id '" + twice + "' was already submitted to run twice (as episode #0); not run twice");
  EXPECT_EQ(finished->episodes(), 3u);
  EXPECT_EQ(finished->errors(), 1u);
  const auto lines = read_lines(dir.path() / "twice" / "episodes.jsonl");
  ASSERT_EQ(lines.size(), 3u);
  int with_error = 0;
  for (const auto& line : lines) {
    const auto e = nlohmann::json::parse(line);
    if (e["error"].is_string() && !e["error"].get<std::string>().empty()) {
      ++with_error;
      EXPECT_EQ(e["id"], twice);
      EXPECT_NE(e["error"].get<std::string>().find("already submitted"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(with_error, 1);
  EXPECT_NE(services.log("coordinator").find("episode #2: episode id '" + twice + "' was already submitted"),
            std::string::npos)
      << services.log("coordinator");
  EXPECT_EQ(services.stop(), 0);
}

TEST(ServicesRobustness, EpisodesInErrorMakeSubmitExitOne) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  TempDir dir;
  const auto world = make_demo_world(dir);
  // A path through a viewpoint the scan does not have: those episodes become error records.
  const auto split = world / "r2r" / "R2R_val_seen.json";
  auto episodes = nlohmann::json::parse(read_text_file(split.string()));
  episodes[0]["path"][1] = "ghost_viewpoint";
  std::ofstream(split) << episodes.dump();
  auto services = launch_services(dir, write_services_config(dir, {.data_root = world}));
  const auto result = run_travel({"submit", "--coordinator", services.coordinator, "--episodes", split.string(),
                                  "--out", dir.file("out"), "--timeout-s", "60"},
                                 dir.file("submit.stderr"));
  EXPECT_EQ(result.status, 1) << result.stderr;
  EXPECT_NE(result.stdout.find("15 episodes (3 errors)"), std::string::npos) << result.stdout;
  EXPECT_NE(result.output().find("ghost_viewpoint"), std::string::npos) << result.output();
  EXPECT_EQ(read_lines(dir.path() / "out" / "episodes.jsonl").size(), 15u);
  EXPECT_EQ(services.stop(), 0);
}

TEST(ServicesRobustness, SilentCoordinatorMakesSubmitExitTwoNamingTheEndpoint) {
  TempDir dir;
  const auto episodes = dir.write("episodes.json", R"([{"path_id": 1, "scan": "s", "heading": 0,
      "path": ["a", "b"], "instructions": ["walk"]}])");
  const std::string nowhere = "ipc://" + dir.file("nobody.ipc");
  const auto result = run_travel({"submit", "--coordinator", nowhere, "--episodes", episodes.string(), "--timeout-s", "1"},
                                 dir.file("submit.stderr"), 30s);
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output().find("the coordinator at " + nowhere), std::string::npos) << result.output();
  EXPECT_EQ(run_travel({"submit", "--episodes", episodes.string()}, dir.file("usage.stderr"), 30s).status, 2)
      << "--coordinator is required";
  EXPECT_EQ(run_travel({"submit", "--coordinator", nowhere}, dir.file("usage2.stderr"), 30s).status, 2);
}

TEST(ServicesRobustness, LauncherRefusesBadArgumentsAndReportsProcessesThatCannotStart) {
  TempDir dir;
  const auto config = write_services_config(dir, {.data_root = dir.path()});
  auto bad_workers = ChildProcess::spawn(bin_path("travel-launch"), {"--config", config.string(), "--workers", "gronding=2"},
                                         {dir.file("bad-workers.log")});
  EXPECT_EQ(bad_workers.wait(30s), 2);
  EXPECT_NE(read_text_file(dir.file("bad-workers.log")).find("gronding=2"), std::string::npos);

  auto no_binaries = ChildProcess::spawn(bin_path("travel-launch"),
                                         {"--config", config.string(), "--bin-dir", dir.file("nowhere"), "--log-dir",
                                          dir.file("logs")},
                                         {dir.file("no-binaries.log")});
  EXPECT_EQ(no_binaries.wait(30s), 2);
  EXPECT_NE(read_text_file(dir.file("no-binaries.log")).find("is it built"), std::string::npos);

  // A worker that fails at start-up (here: a grounding backend no factory knows) is reported,
  // not restarted forever, and the launcher stops the others and exits non-zero.
  // (On a real data root: the coordinator reads its train split for the default ranking.)
  const auto broken = write_services_config(dir, {.data_root = make_demo_world(dir), .grounding_backend = "{kind: nonsense}"});
  auto failing = ChildProcess::spawn(bin_path("travel-launch"),
                                     {"--config", broken.string(), "--log-dir", dir.file("logs"), "--bin-dir", TRAVEL_BIN_DIR},
                                     {dir.file("failing.log")});
  const auto status = failing.wait(60s);
  const std::string log = read_text_file(dir.file("failing.log"));
  EXPECT_EQ(status, 1) << log;
  EXPECT_NE(log.find("exited with status 2 before it was ready"), std::string::npos) << log;
  EXPECT_NE(log.find("nonsense"), std::string::npos) << "the worker's own reason is not shown:\n" << log;
  EXPECT_EQ(log.find("ready coordinator="), std::string::npos);
}

}  // namespace
}  // namespace travel::testing
