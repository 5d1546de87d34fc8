// `travel run --estimate` asks nothing, and its bound holds: a real run of the same config
// against a stand-in server makes no more calls per stage than the estimate says, and no fewer
// grounding calls than the nodes its episodes record as grounded.
#include <gtest/gtest.h>

#include <atomic>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "tests/support/demo_panoramas.hpp"
#include "tests/support/service_processes.hpp"
#include "tests/support/stand_in_model_server.hpp"

namespace travel::testing {
namespace {

// The calls column of the estimate's row for `stage`.
long long estimated_calls(const std::string& output, const std::string& stage) {
  std::smatch match;
  if (!std::regex_search(output, match, std::regex("\n" + stage + " +([0-9]+) +([0-9]+) +([0-9]+) +(\\S+)")))
    return -1;
  return std::stoll(match[1]);
}

TEST(RunEstimate, AsksNothingAndBoundsTheCallsOfARealRun) {
  TRAVEL_SKIP_WITHOUT_GLOVE();  // the embedded retriever
  TempDir dir;
  const auto world = make_demo_world(dir);
  write_panoramas(world, dir.path() / "images");
  StandInModelServer server;
  std::atomic<int> landmark_requests{0}, grounding_requests{0};
  server.on_chat([&](const httplib::Request& request, httplib::Response& response) {
    const bool landmarks = request.body.find("list the landmarks") != std::string::npos;
    ++(landmarks ? landmark_requests : grounding_requests);
    response.set_content(StandInModelServer::chat_reply(landmarks ? "[\"hallway\", \"kitchen\"]" : "[\"yes\", \"no\"]"),
                         "application/json");
  });
  const std::string common = "base_url: " + server.base_url() + ", model: stand-in, cache: none, max_tokens: 100";
  const auto config = dir.write(
      "estimate.yaml",
      "data_root: " + world.string() + "\nmethod: {hypotheses: top_k, ranking: alignment}\nbackends:\n"
      "  landmarks: {kind: llm, " + common + ", pricing: {input_per_mtok: 1, output_per_mtok: 2}}\n"
      "  grounding: {kind: vlm, " + common + ", image_root: " + (dir.path() / "images").string() +
      ", image_max_side: 64, pricing: {input_per_mtok: 2.5, output_per_mtok: 10}}\n");

  const auto estimate = run_travel({"run", "--config", config.string(), "--estimate"}, dir.file("estimate.stderr"));
  ASSERT_EQ(estimate.status, 0) << estimate.output();
  EXPECT_EQ(landmark_requests.load() + grounding_requests.load(), 0);
  const long long landmarks = estimated_calls(estimate.stdout, "landmarks");
  const long long grounding = estimated_calls(estimate.stdout, "grounding");
  ASSERT_GT(landmarks, 0) << estimate.stdout;
  ASSERT_GT(grounding, 0) << estimate.stdout;
  EXPECT_NE(estimate.stdout.find("\ntotal "), std::string::npos) << estimate.stdout;

  const auto run = run_travel({"run", "--config", config.string(), "--out", dir.file("run")}, dir.file("run.stderr"));
  ASSERT_EQ(run.status, 0) << run.output();
  const auto summary = nlohmann::json::parse(read_text_file(dir.file("run/summary.json")));
  EXPECT_EQ(landmarks, summary["episodes"].get<long long>());  // one landmark call per episode
  EXPECT_EQ(landmark_requests.load(), landmarks);
  // Each episode grounds a node at most once, with all its landmarks (grounding_schedule.hpp),
  // and writes the cells it did not ground as null: the nodes of its hypotheses with a grounded
  // cell each cost one call (no reply cache here).
  long long grounded_nodes = 0;
  for (const auto& line : read_lines(dir.path() / "run" / "episodes.jsonl")) {
    const auto e = nlohmann::json::parse(line);
    std::set<std::string> grounded;
    const auto& hypotheses = e["hypotheses"];
    const auto& matrices = e["grounding"];
    ASSERT_TRUE(matrices.is_array() && matrices.size() == hypotheses.size()) << line.substr(0, 300);
    for (size_t h = 0; h < hypotheses.size(); ++h)
      for (const auto& row : matrices[h])
        for (size_t k = 0; k < row.size() && k < hypotheses[h].size(); ++k)
          if (row[k].is_number()) grounded.insert(hypotheses[h][k].get<std::string>());
    grounded_nodes += static_cast<long long>(grounded.size());
  }
  ASSERT_GT(grounded_nodes, 0);
  EXPECT_GE(grounding_requests.load(), grounded_nodes) << "fewer grounding calls than the nodes the episodes grounded";
  EXPECT_LE(grounding_requests.load(), grounding);
}

}  // namespace
}  // namespace travel::testing
