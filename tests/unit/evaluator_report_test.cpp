// The evaluator's report is the same whether it is written from the lines kept in memory as
// results arrive or read back from the run's journal at the close (a budget too small to keep
// them, or one that runs out midway): real results of the demo world, out of order, one
// sequence sent twice (its last record wins).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/env/r2r_episodes.hpp"
#include "common/eval/result_json.hpp"
#include "common/eval/summary.hpp"
#include "common/pipeline/in_process_pipeline.hpp"
#include "common/services/codec.hpp"
#include "common/services/evaluator.hpp"
#include "tests/support/demo_stages.hpp"
#include "tests/support/temp_dir.hpp"
#include "travel/v1/run.pb.h"

namespace travel {
namespace {

namespace fs = std::filesystem;

std::string text_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

v1::EvaluatorReply send(services::Evaluator& evaluator, const v1::EvaluatorMessage& message) {
  v1::EvaluatorReply reply;
  EXPECT_TRUE(reply.ParseFromString(evaluator.handle(message.SerializeAsString())));
  EXPECT_EQ(reply.status().code(), v1::STATUS_CODE_OK) << reply.status().message();
  return reply;
}

TEST(EvaluatorReport, KeptLinesAndTheJournalWriteTheSameReport) {
  if (const auto why = testing::demo_world_missing(); !why.empty()) GTEST_SKIP() << why;
  const testing::DemoStages stages;
  const auto& [config, world, backends, method] = stages;
  const InProcessPipeline pipeline(world, backends.view(), method);
  const auto episodes = load_r2r_episodes(DataRoot(testing::demo_root()).split("val_seen"));
  ASSERT_GE(episodes.size(), 4u);
  std::vector<v1::EpisodeResult> results;
  for (size_t s = 0; s < episodes.size(); ++s) results.push_back(services::to_proto(pipeline.run(episodes[s]), s));
  v1::EpisodeResult superseded = results[1];
  superseded.set_error("a first attempt that failed");

  testing::TempDir dir;
  std::vector<std::pair<std::string, std::string>> reports;  // episodes.jsonl, summary.json
  const size_t whole = services::Evaluator::kDefaultKeptBudgetBytes;
  for (const size_t budget : {whole, size_t{0}, size_t{6000}}) {
    services::Evaluator evaluator(world, method, dir.path() / "journals", nlohmann::json::object(), budget);
    const fs::path out = dir.path() / ("budget-" + std::to_string(budget));
    v1::EvaluatorMessage open;
    open.mutable_open_run()->set_run_id("r");
    open.mutable_open_run()->set_out_dir(out.string());
    send(evaluator, open);
    std::vector<v1::EpisodeResult> order{superseded};
    for (auto it = results.rbegin(); it != results.rend(); ++it) order.push_back(*it);
    for (const auto& result : order) {
      v1::EvaluatorMessage m;
      m.set_run_id("r");
      *m.mutable_result() = result;
      send(evaluator, m);
    }
    v1::EvaluatorMessage close;
    close.mutable_close_run()->set_run_id("r");
    close.mutable_close_run()->set_episodes(results.size());
    send(evaluator, close);
    reports.emplace_back(text_of(out / "episodes.jsonl"), text_of(out / "summary.json"));
  }
  ASSERT_FALSE(reports[0].first.empty());
  EXPECT_EQ(reports[0].first.find("a first attempt that failed"), std::string::npos);
  // One line per episode, in submission order, each the in-process record of that episode;
  // the summary is the in-process summary of them.
  std::vector<EpisodeResult> in_process;
  for (const auto& episode : episodes) in_process.push_back(pipeline.run(episode));
  std::istringstream lines(reports[0].first);
  size_t n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    ASSERT_LT(n, in_process.size());
    EXPECT_EQ(nlohmann::json::parse(line), result_to_json(in_process[n])) << "line " << n + 1;
  }
  EXPECT_EQ(n, episodes.size());
  const auto summary = nlohmann::json::parse(reports[0].second);
  const auto expected = summary_to_json(summarize(in_process, method.repeats, method.success_ndtw));
  EXPECT_EQ(summary["episodes"], episodes.size());
  EXPECT_EQ(summary["errors"], 0);
  EXPECT_EQ(summary["overall"], expected["overall"]);
  EXPECT_EQ(summary["per_scan"], expected["per_scan"]);
  for (size_t r = 1; r < reports.size(); ++r) {
    EXPECT_EQ(reports[r].first, reports[0].first) << "budget case " << r;
    EXPECT_EQ(reports[r].second, reports[0].second) << "budget case " << r;
  }
}

}  // namespace
}  // namespace travel
