// The evaluator's batch handler (what travel-evaluator serves): each message of a batch gets its
// own answer, and the results among them are in the run's journal before any is acknowledged.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/pipeline/run_options.hpp"
#include "common/services/evaluator.hpp"
#include "tests/support/demo_world.hpp"
#include "tests/support/temp_dir.hpp"
#include "travel/v1/run.pb.h"
#include "common/pipeline/scoring.hpp"

namespace travel {
namespace {

namespace fs = std::filesystem;

std::string open_message(const std::string& run_id, const fs::path& out_dir) {
  v1::EvaluatorMessage m;
  m.mutable_open_run()->set_run_id(run_id);
  m.mutable_open_run()->set_out_dir(out_dir.string());
  m.mutable_open_run()->set_split("val_seen");
  return m.SerializeAsString();
}

// An episode that failed in a stage: the evaluator records it as an error record.
std::string failed_result(const std::string& run_id, uint64_t sequence) {
  v1::EvaluatorMessage m;
  m.set_run_id(run_id);
  auto* result = m.mutable_result();
  result->set_sequence(sequence);
  result->mutable_episode()->set_id("101_" + std::to_string(sequence));
  result->mutable_episode()->set_scan("demo_house");
  for (const char* v : {"bed_1", "bed_2", "hall_1"}) result->mutable_episode()->add_reference(v);
  result->set_error("landmarks service failed: test");
  return m.SerializeAsString();
}

size_t lines_of(const fs::path& file) {
  std::ifstream in(file);
  size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(EvaluatorBatch, EachMessageGetsItsOwnAnswerAndTheResultsAreJournaledBeforeTheReplies) {
  if (const auto why = testing::demo_world_missing(); !why.empty()) GTEST_SKIP() << why;
  const fs::path demo = testing::demo_root();
  const World world(DataRoot(demo), MapKind::kConnectivity);
  MethodOptions method;
  testing::TempDir out;
  services::Evaluator evaluator(world, method, out.path() / "journals");
  v1::EvaluatorReply reply;
  ASSERT_TRUE(reply.ParseFromString(evaluator.handle(open_message("r1", out.path()))));
  ASSERT_EQ(reply.status().code(), v1::STATUS_CODE_OK) << reply.status().message();

  std::vector<std::string> bodies;
  for (uint64_t s = 0; s < 5; ++s) bodies.push_back(failed_result("r1", s));
  bodies.push_back("not an EvaluatorMessage \xff\xff");
  bodies.push_back(failed_result("unknown-run", 0));
  const std::vector<std::string_view> views(bodies.begin(), bodies.end());
  const auto outcomes = evaluator.handle_batch(views);
  ASSERT_EQ(outcomes.size(), bodies.size());
  for (size_t i = 0; i < 5; ++i) {
    ASSERT_FALSE(outcomes[i].failure) << outcomes[i].failure->message();
    ASSERT_TRUE(reply.ParseFromString(outcomes[i].reply));
    EXPECT_EQ(reply.status().code(), v1::STATUS_CODE_OK) << reply.status().message();
    EXPECT_EQ(reply.episode_error(), "landmarks service failed: test");
  }
  ASSERT_TRUE(outcomes[5].failure);
  EXPECT_EQ(outcomes[5].failure->code(), v1::STATUS_CODE_INVALID_ARGUMENT);
  ASSERT_FALSE(outcomes[6].failure);
  ASSERT_TRUE(reply.ParseFromString(outcomes[6].reply));
  EXPECT_EQ(reply.status().code(), v1::STATUS_CODE_NOT_FOUND);
  // The journal header and the five results are in the file when the batch's answers exist.
  EXPECT_EQ(lines_of(out.path() / "journals" / "r1.evaluator.journal"), 6u);

  v1::EvaluatorMessage close;
  close.mutable_close_run()->set_run_id("r1");
  close.mutable_close_run()->set_episodes(5);
  ASSERT_TRUE(reply.ParseFromString(evaluator.handle(close.SerializeAsString())));
  ASSERT_EQ(reply.status().code(), v1::STATUS_CODE_OK) << reply.status().message();
  EXPECT_EQ(lines_of(out.path() / "episodes.jsonl"), 5u);
  EXPECT_EQ(reply.errors(), 5u);
}

// A coordinator killed after the evaluator closed its run, but before it heard the answer,
// opens the run again from its journal (finished_before > 0) and closes it again: it gets the
// same answer, not an empty new run. An open without finished_before is a new run of that id.
TEST(EvaluatorBatch, ARestartedCoordinatorsResumedOpenOfAClosedRunKeepsTheCloseAnswer) {
  if (const auto why = testing::demo_world_missing(); !why.empty()) GTEST_SKIP() << why;
  const fs::path demo = testing::demo_root();
  const World world(DataRoot(demo), MapKind::kConnectivity);
  testing::TempDir out;
  services::Evaluator evaluator(world, MethodOptions{}, out.path() / "journals");
  const auto answer = [&](const std::string& body) {
    v1::EvaluatorReply reply;
    EXPECT_TRUE(reply.ParseFromString(evaluator.handle(body)));
    return reply;
  };
  ASSERT_EQ(answer(open_message("r1", out.path())).status().code(), v1::STATUS_CODE_OK);
  for (uint64_t s = 0; s < 3; ++s) ASSERT_EQ(answer(failed_result("r1", s)).status().code(), v1::STATUS_CODE_OK);
  v1::EvaluatorMessage close;
  close.mutable_close_run()->set_run_id("r1");
  close.mutable_close_run()->set_episodes(3);
  const std::string first = evaluator.handle(close.SerializeAsString());
  v1::EvaluatorReply first_reply;
  ASSERT_TRUE(first_reply.ParseFromString(first));
  ASSERT_EQ(first_reply.status().code(), v1::STATUS_CODE_OK) << first_reply.status().message();
  EXPECT_FALSE(first_reply.summary_json().empty());

  v1::EvaluatorMessage resumed;
  resumed.ParseFromString(open_message("r1", out.path()));
  resumed.mutable_open_run()->set_finished_before(3);
  ASSERT_EQ(answer(resumed.SerializeAsString()).status().code(), v1::STATUS_CODE_OK);
  EXPECT_EQ(evaluator.handle(close.SerializeAsString()), first);

  ASSERT_EQ(answer(open_message("r1", out.path())).status().code(), v1::STATUS_CODE_OK);
  const auto fresh = answer(close.SerializeAsString());
  EXPECT_EQ(fresh.status().code(), v1::STATUS_CODE_INVALID_ARGUMENT);
  EXPECT_NE(fresh.status().message().find("0 results arrived"), std::string::npos) << fresh.status().message();
}

// The run's options come with its opening: the evaluator refuses a run whose map, repeats or
// success threshold it does not share, and writes the run's options into summary.json.
TEST(EvaluatorBatch, ARunWhoseEvaluatorOptionsDifferIsRefusedAndTheRunsOptionsAreWritten) {
  if (const auto why = testing::demo_world_missing(); !why.empty()) GTEST_SKIP() << why;
  const fs::path demo = testing::demo_root();
  const World world(DataRoot(demo), MapKind::kConnectivity);
  testing::TempDir out;
  services::Evaluator evaluator(world, MethodOptions{}, out.path() / "journals");
  evaluator.check_options(run_options(parse_config("", "")), "travel-evaluator (test)");
  const auto open_with = [&](const std::string& run_id, const std::string& yaml) {
    v1::EvaluatorMessage m;
    m.mutable_open_run()->set_run_id(run_id);
    m.mutable_open_run()->set_out_dir((out.path() / run_id).string());
    for (const auto& [key, value] : run_options(parse_config(yaml, "run.yaml")))
      (*m.mutable_open_run()->mutable_method_options())[key] = value;
    v1::EvaluatorReply reply;
    EXPECT_TRUE(reply.ParseFromString(evaluator.handle(m.SerializeAsString())));
    return reply.status();
  };
  const auto refused = open_with("other", "method: {success_ndtw: 0.9}");
  EXPECT_EQ(refused.code(), v1::STATUS_CODE_FAILED_PRECONDITION);
  EXPECT_NE(refused.message().find("travel-evaluator (test) was started with other options than the run: "
                                   "method.success_ndtw is 0.87 here, 0.9 in the run"),
            std::string::npos)
      << refused.message();
  // A grounding threshold is no business of the evaluator's.
  ASSERT_EQ(open_with("same", "backends: {grounding: {threshold: 0.5}}").code(), v1::STATUS_CODE_OK);
  v1::EvaluatorMessage close;
  close.mutable_close_run()->set_run_id("same");
  v1::EvaluatorReply closed;
  ASSERT_TRUE(closed.ParseFromString(evaluator.handle(close.SerializeAsString())));
  ASSERT_EQ(closed.status().code(), v1::STATUS_CODE_OK) << closed.status().message();
  std::ifstream in(out.path() / "same" / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["options"]["backends.grounding.threshold"], "0.5");
  EXPECT_EQ(summary["options_digest"], options_digest(run_options(parse_config("backends: {grounding: {threshold: 0.5}}", ""))));
}

// Each result is answered with its record (the episodes.jsonl line and predictions.json entry);
// asked for again by sequence (a client that sent a finished episode again), the same record; a
// run without an out_dir leaves no file on the evaluator's host but its journal, until closed.
TEST(EvaluatorBatch, EachResultIsAnsweredWithItsRecordAndARunWithoutOutDirWritesNoFiles) {
  if (const auto why = testing::demo_world_missing(); !why.empty()) GTEST_SKIP() << why;
  const fs::path demo = testing::demo_root();
  const World world(DataRoot(demo), MapKind::kConnectivity);
  testing::TempDir dir;
  services::Evaluator evaluator(world, MethodOptions{}, dir.path() / "journals");
  const auto answer = [&](const v1::EvaluatorMessage& m) {
    v1::EvaluatorReply reply;
    EXPECT_TRUE(reply.ParseFromString(evaluator.handle(m.SerializeAsString())));
    return reply;
  };
  v1::EvaluatorMessage open;
  open.mutable_open_run()->set_run_id("r2");
  ASSERT_EQ(answer(open).status().code(), v1::STATUS_CODE_OK);
  std::vector<std::string> records;
  for (uint64_t s = 0; s < 2; ++s) {
    v1::EvaluatorMessage m;
    m.ParseFromString(failed_result("r2", s));
    const auto reply = answer(m);
    ASSERT_EQ(reply.status().code(), v1::STATUS_CODE_OK) << reply.status().message();
    const auto record = nlohmann::json::parse(reply.record());
    EXPECT_EQ(record["id"], "101_" + std::to_string(s));
    EXPECT_EQ(record["error"], "landmarks service failed: test");
    EXPECT_EQ(nlohmann::json::parse(reply.prediction()),
              (nlohmann::json{{"instr_id", "101_" + std::to_string(s)}, {"trajectory", {{"bed_1", 0.0, 0.0}}}}));
    records.push_back(reply.record());
  }
  v1::EvaluatorMessage again;
  again.set_run_id("r2");
  again.mutable_record_of()->set_sequence(1);
  const auto repeated = answer(again);
  ASSERT_EQ(repeated.status().code(), v1::STATUS_CODE_OK) << repeated.status().message();
  EXPECT_EQ(repeated.record(), records[1]);
  EXPECT_EQ(repeated.episode_id(), "101_1");
  again.mutable_record_of()->set_sequence(7);
  EXPECT_EQ(answer(again).status().code(), v1::STATUS_CODE_INVALID_ARGUMENT);
  again.set_run_id("not-open");
  EXPECT_EQ(answer(again).status().code(), v1::STATUS_CODE_NOT_FOUND);

  v1::EvaluatorMessage close;
  close.mutable_close_run()->set_run_id("r2");
  close.mutable_close_run()->set_episodes(2);
  const auto closed = answer(close);
  ASSERT_EQ(closed.status().code(), v1::STATUS_CODE_OK) << closed.status().message();
  const auto summary = nlohmann::json::parse(closed.summary_json());
  EXPECT_EQ(summary["episodes"], 2);
  EXPECT_EQ(summary["errors"], 2);
  EXPECT_EQ(summary["run_id"], "r2");
  EXPECT_NE(closed.summary_md().find("|"), std::string::npos) << closed.summary_md();
  // Nothing but the journals directory, and it is empty now.
  std::vector<std::string> left;
  for (const auto& entry : fs::recursive_directory_iterator(dir.path())) left.push_back(entry.path().string());
  EXPECT_EQ(left, (std::vector<std::string>{(dir.path() / "journals").string()}));
}

}  // namespace
}  // namespace travel
