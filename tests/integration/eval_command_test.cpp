// `travel eval` on the demo world: any agent's trajectories scored as a run scores its own, and
// each bad input answered as the README says.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/service_processes.hpp"

namespace travel::testing {
namespace {

class EvalCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    world_ = make_demo_world(dir_);
    for (const auto& e : nlohmann::json::parse(read_text_file((world_ / "r2r" / "R2R_val_seen.json").string())))
      for (size_t k = 0; k < e["instructions"].size(); ++k)
        reference_[std::to_string(e["path_id"].get<int>()) + "_" + std::to_string(k)] = e["path"].get<std::vector<std::string>>();
  }
  // The shortest-path agent: every episode's reference path, in the R2R results format.
  nlohmann::json reference_agent() const {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& [id, path] : reference_) {
      nlohmann::json trajectory = nlohmann::json::array();
      for (const auto& vp : path) trajectory.push_back({vp, 0.0, 0.0});
      out.push_back({{"instr_id", id}, {"trajectory", trajectory}});
    }
    return out;
  }
  // The file's extension picks its format: .jsonl is a run's episodes.jsonl.
  CliResult eval(const std::string& predictions_text, std::vector<std::string> extra = {},
                 const std::string& extension = ".json") {
    const auto file = dir_.write("predictions-" + std::to_string(++runs_) + extension, predictions_text);
    std::vector<std::string> args{"eval", "--predictions", file.string(), "--data", world_.string(), "--out", out()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_travel(args, dir_.file("eval.stderr"));
  }
  std::string out() const { return dir_.file("eval-" + std::to_string(runs_)); }
  nlohmann::json summary() const { return nlohmann::json::parse(read_text_file(out() + "/summary.json")); }
  std::map<std::string, nlohmann::json> records() const {
    std::map<std::string, nlohmann::json> by_id;
    for (const auto& line : read_lines(out() + "/episodes.jsonl")) {
      auto e = nlohmann::json::parse(line);
      by_id[e["id"]] = e;
    }
    return by_id;
  }

  TempDir dir_;
  std::filesystem::path world_;
  std::map<std::string, std::vector<std::string>> reference_;
  int runs_ = 0;
};

TEST_F(EvalCommand, TheShortestPathAgentScoresSrSplAndNdtwOfOne) {
  const auto result = eval(reference_agent().dump());
  ASSERT_EQ(result.status, 0) << result.output();
  const auto s = summary();
  EXPECT_EQ(s["episodes"], 15);
  EXPECT_EQ(s["errors"], 0);
  EXPECT_DOUBLE_EQ(s["overall"]["sr"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["overall"]["spl"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(s["overall"]["ndtw"].get<double>(), 1.0);
  EXPECT_TRUE(std::filesystem::exists(out() + "/predictions.json"));
}

TEST_F(EvalCommand, ARunsOwnPredictionsReproduceItsFirstRepeatMetricsExactly) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  const auto run = run_travel({"run", "--data", world_.string(), "--out", dir_.file("run")}, dir_.file("run.stderr"));
  ASSERT_EQ(run.status, 0) << run.output();
  std::map<std::string, nlohmann::json> metrics;
  for (const auto& line : read_lines(dir_.path() / "run" / "episodes.jsonl")) {
    const auto e = nlohmann::json::parse(line);
    metrics[e["id"]] = e["metrics"];
  }
  for (const std::string file : {"predictions.json", "episodes.jsonl"}) {
    const auto result = eval(read_text_file(dir_.file("run/" + file)), {}, std::filesystem::path(file).extension().string());
    ASSERT_EQ(result.status, 0) << result.output();
    const auto scored = records();
    ASSERT_EQ(scored.size(), metrics.size());
    for (const auto& [id, m] : metrics) EXPECT_EQ(scored.at(id)["metrics"], m) << file << " " << id;
  }
}

TEST_F(EvalCommand, AnInstrIdNotInTheSplitIsAnErrorUnlessIgnored) {
  auto predictions = reference_agent();
  predictions.push_back({{"instr_id", "999_0"}, {"trajectory", {{"bed_1", 0.0, 0.0}}}});
  const auto refused = eval(predictions.dump());
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.output().find("999_0"), std::string::npos) << refused.output();
  const auto ignored = eval(predictions.dump(), {"--ignore-unknown"});
  ASSERT_EQ(ignored.status, 0) << ignored.output();
  EXPECT_EQ(summary()["unknown"], nlohmann::json::array({"999_0"}));
}

TEST_F(EvalCommand, AMissingEpisodeCountsAsNeverMovedAndTheExitCodeSaysSo) {
  auto predictions = reference_agent();
  const std::string dropped = predictions[0]["instr_id"];
  predictions.erase(predictions.begin());
  const auto result = eval(predictions.dump());
  EXPECT_EQ(result.status, 1) << result.output();
  const auto s = summary();
  EXPECT_EQ(s["missing"], nlohmann::json::array({dropped}));
  EXPECT_EQ(s["overall"]["episodes"], 15);
  EXPECT_EQ(s["errors"], 1);
  const auto record = records().at(dropped);
  EXPECT_TRUE(record["error"].is_string());
  EXPECT_DOUBLE_EQ(record["metrics"]["tl"].get<double>(), 0.0);  // never moved
}

TEST_F(EvalCommand, ABadTrajectoryBecomesAnErrorRecordNamingTheEntryAndTheStep) {
  auto predictions = reference_agent();
  predictions[0]["trajectory"][0][0] = "office_1";                      // not the episode's start
  predictions[1]["trajectory"].push_back({"no_such_place", 0.0, 0.0});  // not in the scan
  const std::string start = predictions[2]["trajectory"][0][0];
  predictions[2]["trajectory"] = {{start, 0.0, 0.0}, {start, 1.0, 0.0}, {"office_1", 0.0, 0.0}};  // turn in place, then a jump
  const auto result = eval(predictions.dump());
  ASSERT_EQ(result.status, 0) << result.output();
  const auto scored = records();
  const auto error_of = [&](size_t entry) { return scored.at(predictions[entry]["instr_id"])["error"].get<std::string>(); };
  EXPECT_NE(error_of(0).find("entry 0"), std::string::npos) << error_of(0);
  EXPECT_NE(error_of(0).find("starts at office_1"), std::string::npos) << error_of(0);
  EXPECT_NE(error_of(1).find("viewpoint no_such_place is not in scan demo_house"), std::string::npos) << error_of(1);
  EXPECT_NE(error_of(2).find("step 1"), std::string::npos) << error_of(2);  // the repeat counted once
  EXPECT_NE(error_of(2).find("are not neighbours"), std::string::npos) << error_of(2);
  EXPECT_EQ(summary()["errors"], 3);
  EXPECT_EQ(summary()["overall"]["episodes"], 15);
}

TEST_F(EvalCommand, ADuplicateEntryAFileThatIsNotJsonOrNotAListIsRefusedNamingWhere) {
  auto predictions = reference_agent();
  predictions.push_back(predictions[3]);
  const auto duplicate = eval(predictions.dump());
  EXPECT_EQ(duplicate.status, 2);
  EXPECT_NE(duplicate.output().find("given twice (entries 3 and 15)"), std::string::npos) << duplicate.output();
  const auto garbled = eval("[{\"instr_id\": \"101_0\", \"trajectory\": [[\"bed_1\", 0, 0]]}, {oops");
  EXPECT_EQ(garbled.status, 2);
  EXPECT_NE(garbled.output().find("is not JSON (at byte"), std::string::npos) << garbled.output();
  const auto object = eval("{\"instr_id\": \"101_0\"}");
  EXPECT_EQ(object.status, 2);
  EXPECT_NE(object.output().find("is not a list"), std::string::npos) << object.output();
}

// REVERIE's scoring of any agent: success by the target's visibility from the stop, RGS by each
// entry's predObjId; the ids are REVERIE's, so an R2R read of them names them unknown.
TEST_F(EvalCommand, ReverieScoresTheTargetsVisibilityAndEachEntrysPredObjId) {
  const auto episodes = nlohmann::json::parse(read_text_file((world_ / "reverie" / "REVERIE_val_seen.json").string()));
  nlohmann::json predictions = nlohmann::json::array();
  for (const auto& e : episodes)
    for (size_t k = 0; k < e["instructions"].size(); ++k) {
      nlohmann::json trajectory = nlohmann::json::array();
      for (const auto& vp : e["path"]) trajectory.push_back({vp, 0.0, 0.0});
      predictions.push_back({{"instr_id", e["id"].get<std::string>() + "_" + std::to_string(k)}, {"trajectory", trajectory}});
    }
  ASSERT_EQ(predictions.size(), 6u);
  predictions[0]["predObjId"] = 60;  // 201_60_0: the target
  predictions[1]["predObjId"] = 62;  // 201_60_1: another object in view
  predictions[2]["predObjId"] = 62;  // 201_62_0: the target
  // 202_121_0 stops one short of the kitchen's far end: within 3 m of the goal, target not in view.
  predictions[3]["trajectory"].erase(predictions[3]["trajectory"].size() - 1);
  const auto result = eval(predictions.dump(), {"--task", "reverie"});
  ASSERT_EQ(result.status, 0) << result.output();
  const auto s = summary();
  EXPECT_EQ(s["task"], "reverie");
  EXPECT_EQ(s["episodes"], 6);
  EXPECT_NEAR(s["overall"]["sr"].get<double>(), 5.0 / 6, 1e-12);
  EXPECT_NEAR(s["overall"]["rgs"].get<double>(), 2.0 / 6, 1e-12);
  EXPECT_NEAR(s["overall"]["rgspl"].get<double>(), 2.0 / 6, 1e-12);
  const auto scored = records();
  EXPECT_EQ(scored.at("202_121_0")["metrics"]["sr"], false);
  EXPECT_LT(scored.at("202_121_0")["metrics"]["ne"].get<double>(), 3.0);
  EXPECT_EQ(scored.at("201_60_1")["metrics"]["rgs"], false);
  const auto written = nlohmann::json::parse(read_text_file(out() + "/predictions.json"));
  EXPECT_EQ(written[0]["predObjId"], 60);
  EXPECT_EQ(written[3]["predObjId"], -1);  // pointed at nothing

  const auto as_r2r = eval(predictions.dump());
  EXPECT_EQ(as_r2r.status, 2);
  EXPECT_NE(as_r2r.output().find("no episode of val_seen"), std::string::npos) << as_r2r.output();
  predictions[4]["predObjId"] = "the desk";
  const auto bad = eval(predictions.dump(), {"--task", "reverie"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output().find("entry 4 (203_160_0): field 'predObjId' is \"the desk\", not an object id"), std::string::npos)
      << bad.output();
}

}  // namespace
}  // namespace travel::testing
