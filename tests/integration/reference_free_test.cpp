// Episodes without a reference path ("start" instead of "path", or a path of the start alone)
// are navigated like any other, in both modes: the same landmarks, goals, hypotheses and chosen
// path as the same episode with its reference, and no metrics; summary.json counts them apart.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/support/service_processes.hpp"

namespace travel::testing {
namespace {

nlohmann::json read_json(const std::filesystem::path& file) { return nlohmann::json::parse(read_text_file(file.string())); }

std::map<std::string, nlohmann::json> records(const std::filesystem::path& run) {
  std::map<std::string, nlohmann::json> out;
  for (const auto& line : read_lines(run / "episodes.jsonl")) {
    auto record = nlohmann::json::parse(line);
    const std::string id = record["id"];
    out[id] = std::move(record);
  }
  return out;
}

TEST(ReferenceFree, NavigatedAsWithAReferenceInBothModesAndNeverScored) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  TempDir dir;
  const auto world = make_demo_world(dir);
  // The same paths: every other one gives "start", the rest a path of the start alone.
  auto paths = read_json(world / "r2r" / "R2R_val_seen.json");
  ASSERT_GE(paths.size(), 2u);
  for (size_t i = 0; i < paths.size(); ++i) {
    const std::string start = paths[i]["path"][0];
    if (i % 2 == 0) {
      paths[i].erase("path");
      paths[i]["start"] = start;
    } else {
      paths[i]["path"] = nlohmann::json::array({start});
    }
  }
  std::ofstream(world / "r2r" / "R2R_unmapped.json") << paths.dump();

  const auto with = run_travel({"run", "--data", world.string(), "--out", dir.file("with")}, dir.file("with.stderr"));
  ASSERT_EQ(with.status, 0) << with.output();
  for (const std::string mode : {"in-process", "services"}) {
    const auto run = run_travel({"run", "--mode", mode, "--data", world.string(), "--split", "unmapped", "--out",
                                 dir.file(mode), "--report", dir.file(mode + "-report")},
                                dir.file(mode + ".stderr"));
    ASSERT_EQ(run.status, 0) << run.output();
  }
  EXPECT_EQ(read_text_file(dir.file("in-process/episodes.jsonl")), read_text_file(dir.file("services/episodes.jsonl")));

  const auto scored = records(dir.path() / "with"), navigated = records(dir.path() / "in-process");
  ASSERT_EQ(scored.size(), navigated.size());
  for (const auto& [id, r] : navigated) {
    const auto& s = scored.at(id);
    for (const char* key : {"landmarks", "goals", "retrieved_last", "hypotheses", "grounding", "scores", "chosen",
                            "chosen_per_repeat", "start"})
      EXPECT_EQ(r[key], s[key]) << id << " " << key;
    EXPECT_TRUE(r["reference"].is_null()) << id;
    EXPECT_TRUE(r["metrics"].is_null()) << id;
    EXPECT_FALSE(r.contains("metrics_per_repeat")) << id;
    EXPECT_TRUE(r["error"].is_null()) << id;
  }
  const auto summary = read_json(dir.path() / "in-process" / "summary.json");
  EXPECT_EQ(summary["episodes"], navigated.size());
  EXPECT_EQ(summary["errors"], 0);
  EXPECT_EQ(summary["unscored"], navigated.size());
  EXPECT_EQ(summary["reference_free"], navigated.size());
  EXPECT_EQ(summary["overall"]["episodes"], 0);
  EXPECT_EQ(summary["retrieval_precision_at_10"]["pairs"], 0);
  EXPECT_EQ(read_json(dir.path() / "services" / "summary.json")["reference_free"], navigated.size());
  EXPECT_EQ(read_json(dir.path() / "in-process" / "predictions.json").size(), navigated.size());
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "in-process-report" / "index.html"));
}

TEST(ReferenceFree, BothPathAndStartIsAnErrorNamingTheEntry) {
  TempDir dir;
  const auto world = make_demo_world(dir);
  auto paths = read_json(world / "r2r" / "R2R_val_seen.json");
  paths[0]["start"] = paths[0]["path"][0];
  std::ofstream(world / "r2r" / "R2R_both.json") << paths.dump();
  const auto run = run_travel({"run", "--data", world.string(), "--split", "both", "--out", dir.file("both")},
                              dir.file("both.stderr"));
  EXPECT_EQ(run.status, 2) << run.output();
  EXPECT_NE(run.output().find("entry 0"), std::string::npos) << run.output();
  EXPECT_NE(run.output().find("give 'path' or 'start', not both"), std::string::npos) << run.output();
}

}  // namespace
}  // namespace travel::testing
