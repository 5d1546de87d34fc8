// Writes seed inputs for the protobuf and frame harnesses from real traffic: each episode of the
// demo world (or another data root) goes through the in-process pipeline with the embedded
// backends of configs/local.yaml, and the messages the services would exchange for it are
// serialized in each harness's input format.
//   travel_fuzz_seeds OUT_DIR [DATA_ROOT [SPLIT [MAX_EPISODES]]]
// writes OUT_DIR/{proto_messages,service_requests,broker_frames}/<name>.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "bench/fuzz/harness_support.hpp"
#include "common/config/config.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/pipeline/episode_flow.hpp"
#include "common/pipeline/loaded_pipeline.hpp"
#include "common/services/codec.hpp"
#include "travel/v1/run.pb.h"
#include "common/pipeline/planning.hpp"

namespace {

using namespace travel;
namespace fs = std::filesystem;

void write(const fs::path& file, const std::string& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << bytes;
}

std::string piece(const std::string& bytes) {
  const size_t n = std::min<size_t>(bytes.size(), 0xffff);
  return std::string{static_cast<char>(n & 0xff), static_cast<char>(n >> 8)} + bytes.substr(0, n);
}

// One broker_frames message: peer byte, frame count, length-prefixed frames.
std::string broker_message(int peer, const std::vector<std::string>& frames) {
  std::string out{static_cast<char>(peer), static_cast<char>(frames.size())};
  for (const auto& f : frames) out += piece(f);
  return out;
}

template <typename Message>
void header(Message& m, const std::string& episode) {
  m.mutable_header()->set_request_id("seed-" + episode);
  m.mutable_header()->set_episode_id(episode);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: travel_fuzz_seeds OUT_DIR [DATA_ROOT [SPLIT [MAX_EPISODES]]]\n";
    return 2;
  }
  fuzz::quiet_logs();
  const fs::path out = argv[1];
  Config config = load_config(resolve_project_file("configs/local.yaml"));
  config.data_root = argc > 2 ? fs::path(argv[2]) : fuzz::demo_world();
  const std::string split = argc > 3 ? argv[3] : "val_seen";
  const size_t max_episodes = argc > 4 ? std::stoul(argv[4]) : 20;
  config.map = "connectivity";
  const LoadedPipeline loaded(config, {.landmarks = true, .retrieval = true, .grounding = true, .rating = false});
  const World& world = loaded.world();
  const MethodOptions& method = loaded.method();
  const InProcessPipeline& pipeline = loaded.pipeline();

  auto episodes = load_r2r_episodes(DataRoot(config.data_root).split(split));
  if (episodes.size() > max_episodes) episodes.resize(max_episodes);
  const std::string origin = fs::path(config.data_root).filename().string();
  uint64_t sequence = 0;
  for (const Episode& episode : episodes) {
    const EpisodeResult r = pipeline.run(episode);
    const std::string name = origin + "-" + episode.id;
    auto seed = [&](const fs::path& dir, int selector, const std::string& body) {
      write(out / dir / (name + "-" + std::to_string(selector)), std::string(1, static_cast<char>(selector)) + body);
    };

    v1::LandmarksRequest landmarks;
    header(landmarks, episode.id);
    landmarks.set_instruction(episode.instruction);
    v1::LandmarksReply landmarks_reply;
    for (const auto& l : r.landmarks) landmarks_reply.add_landmarks(l);
    v1::RetrievalRequest retrieval;
    header(retrieval, episode.id);
    retrieval.set_scan(episode.scan);
    for (const auto& l : r.landmarks) retrieval.add_landmarks(l);
    retrieval.set_k(EpisodeFlow(episode, method).retrieval_ask().k);
    v1::RetrievalReply retrieval_reply;
    services::to_proto(r.goals, retrieval_reply.mutable_goals());
    v1::PathsRequest paths;
    header(paths, episode.id);
    paths.set_scan(episode.scan);
    paths.set_start(episode.reference.front());
    services::to_proto(r.goals, paths.mutable_goals());
    paths.set_landmark_count(static_cast<int>(r.landmarks.size()));
    paths.set_heading(episode.heading);
    v1::PathsReply paths_reply;
    services::to_proto(HypothesisTable::of(r.hypotheses), paths_reply.mutable_hypotheses());
    v1::GroundingRequest grounding;
    header(grounding, episode.id);
    grounding.set_scan(episode.scan);
    for (const auto& l : r.landmarks) grounding.add_landmarks(l);
    const auto nodes = distinct_nodes(r.hypotheses);
    for (size_t i = 0; i < nodes.size() && i < 8; ++i) grounding.add_nodes(nodes[i]);
    v1::GroundingReply grounding_reply;
    if (!r.grounding.empty()) services::to_proto(r.grounding.front(), grounding_reply.mutable_matrix());
    v1::AlignmentRequest alignment;
    header(alignment, episode.id);
    MethodOptions ground_all = method;
    ground_all.lazy_grounding = false;
    GroundingSchedule schedule(r.hypotheses, r.landmarks.size(), episode.instruction, ground_all);
    for (size_t h = 0; h < r.grounding.size() && h < r.hypotheses.size(); ++h)
      schedule.record(r.hypotheses[h].path, r.grounding[h]);
    services::to_proto(schedule, &alignment);
    alignment.set_repeats(method.repeats);
    alignment.set_seed(method.seed);
    alignment.set_instruction(episode.instruction);
    v1::AlignmentReply alignment_reply;
    for (double s : r.scores) alignment_reply.add_scores(s);
    for (int c : r.chosen) alignment_reply.add_chosen(c);
    v1::RatingRequest rating;
    header(rating, episode.id);
    rating.set_scan(episode.scan);
    rating.set_instruction(episode.instruction);
    for (const auto& l : r.landmarks) rating.add_landmarks(l);
    services::to_proto(r.hypotheses, rating.mutable_hypotheses());
    v1::RatingReply rating_reply;
    for (double s : r.scores) rating_reply.add_scores(s);

    v1::ClientMessage open, batch, close;
    open.mutable_open_run()->set_run_id("seed");
    open.mutable_open_run()->set_out_dir("out/seed");
    batch.mutable_episodes()->set_run_id("seed");
    *batch.mutable_episodes()->add_episodes() = services::to_proto(episode);
    close.mutable_close_run()->set_run_id("seed");
    close.mutable_close_run()->set_episodes(1);
    v1::CoordinatorMessage done;
    done.mutable_episode_done()->set_run_id("seed");
    done.mutable_episode_done()->set_episode_id(episode.id);
    v1::EvaluatorMessage eval_open, eval_result, eval_close;
    *eval_open.mutable_open_run() = open.open_run();
    eval_result.set_run_id("seed");
    *eval_result.mutable_result() = services::to_proto(r, sequence++);
    *eval_close.mutable_close_run() = close.close_run();
    v1::EvaluatorReply eval_reply;
    eval_reply.mutable_status()->set_code(v1::STATUS_CODE_OK);
    v1::Status status;
    status.set_code(v1::STATUS_CODE_INVALID_ARGUMENT);
    status.set_message("seed status");

    // fuzz_proto_messages: the selector is the index in its kMessages.
    const std::vector<const google::protobuf::Message*> messages = {
        &status, &landmarks, &landmarks_reply, &retrieval, &retrieval_reply, &paths, &paths_reply, &grounding,
        &grounding_reply, &alignment, &alignment_reply, &rating, &rating_reply, &batch, &done, &eval_result, &eval_reply};
    for (size_t i = 0; i < messages.size(); ++i) seed("proto_messages", static_cast<int>(i), messages[i]->SerializeAsString());

    // fuzz_service_requests: landmarks, retrieval, paths, grounding, alignment, evaluator.
    const std::vector<const google::protobuf::Message*> requests = {&landmarks, &retrieval, &paths, &grounding, &alignment};
    for (size_t i = 0; i < requests.size(); ++i) seed("service_requests", static_cast<int>(i), requests[i]->SerializeAsString());
    seed("service_requests", 5,
         piece(eval_open.SerializeAsString()) + piece(eval_result.SerializeAsString()) + piece(eval_close.SerializeAsString()));

    // fuzz_broker_frames: peer-a serves "grounding", peer-b asks it; peer-a answers and leaves.
    const std::string body = grounding.SerializeAsString();
    write(out / "broker_frames" / (name + "-round-trip"),
          broker_message(0, {"", "MDPW02", "\x01", "grounding"}) +
              broker_message(1, {"", "MDPC02", "\x01", "grounding", "req-" + episode.id, "5000", body}) +
              broker_message(0, {"", "MDPW02", "\x03", "peer-b", "req-" + episode.id, grounding_reply.SerializeAsString()}) +
              broker_message(0, {"", "MDPW02", "\x04"}) + broker_message(0, {"", "MDPW02", "\x05"}));
    write(out / "broker_frames" / (name + "-queued"),
          broker_message(1, {"", "MDPC02", "\x01", "paths", "req-" + episode.id, "30", paths.SerializeAsString()}) +
              broker_message(0, {"", "MDPW02", "\x06", "peer-b", "req-" + episode.id, status.SerializeAsString()}));
  }
  std::cout << "seeds from " << episodes.size() << " episodes of " << config.data_root << " in " << out << "\n";
  return 0;
}
