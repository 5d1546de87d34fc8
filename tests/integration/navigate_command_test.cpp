// `travel navigate` on the demo world: the path of an R2R episode's instruction from its start
// is the one `travel run` chooses for that episode; in-process and through running services
// give the same record; bad input names what is wrong.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/service_processes.hpp"

namespace travel::testing {
namespace {

TEST(NavigateCommand, SamePathAsTheRunInProcessAndThroughTheServices) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  TempDir dir;
  ServicesSetup setup;
  setup.data_root = make_demo_world(dir);
  const auto config = write_services_config(dir, setup);
  const auto run = run_travel({"run", "--config", config.string(), "--out", dir.file("run")}, dir.file("run.stderr"));
  ASSERT_EQ(run.status, 0) << run.output();
  const auto episode = nlohmann::json::parse(read_lines(dir.path() / "run" / "episodes.jsonl").front());
  const std::string heading = episode["heading"].dump();  // every digit: the heading weighs in the ranking
  const std::vector<std::string> ask{"navigate", "--config", config.string(), "--scan", episode["scan"],
                                     "--start", episode["start"], "--heading", heading, "--id", episode["id"]};

  auto args = ask;
  args.insert(args.end(), {"--json", episode["instruction"]});
  const auto here = run_travel(args, dir.file("here.stderr"));
  ASSERT_EQ(here.status, 0) << here.output();
  const auto record = nlohmann::json::parse(here.stdout.substr(here.stdout.find('{')));
  EXPECT_EQ(record["chosen"], episode["chosen"]);
  EXPECT_EQ(record["landmarks"], episode["landmarks"]);
  EXPECT_TRUE(record["reference"].is_null());
  EXPECT_TRUE(record["metrics"].is_null());

  args = ask;
  args.insert(args.end(), {"--png", dir.file("path.png"), episode["instruction"]});
  const auto text = run_travel(args, dir.file("text.stderr"));
  ASSERT_EQ(text.status, 0) << text.output();
  EXPECT_NE(text.stdout.find("path (" + std::to_string(episode["chosen"].size()) + " viewpoints):"), std::string::npos)
      << text.stdout;
  EXPECT_NE(text.stdout.find(episode["chosen"].back().get<std::string>()), std::string::npos) << text.stdout;
  EXPECT_NE(text.stdout.find("floor "), std::string::npos) << text.stdout;
  EXPECT_GT(std::filesystem::file_size(dir.path() / "path.png"), 0u);

  auto services = launch_services(dir, config);
  args = ask;
  args.insert(args.end(), {"--coordinator", services.coordinator, "--json", episode["instruction"]});
  const auto there = run_travel(args, dir.file("there.stderr"));
  ASSERT_EQ(there.status, 0) << there.output();
  EXPECT_EQ(nlohmann::json::parse(there.stdout.substr(there.stdout.find('{'))), record);
  services.stop();
}

TEST(NavigateCommand, BadInputNamesTheOptionAtFault) {
  TRAVEL_SKIP_WITHOUT_GLOVE();  // the pipeline is built before the request is checked
  TempDir dir;
  const auto world = make_demo_world(dir);
  const auto episode = nlohmann::json::parse(read_text_file((world / "r2r" / "R2R_val_seen.json").string()))[0];
  const std::string scan = episode["scan"], start = episode["path"][0];
  const auto ask = [&](const std::string& s, const std::string& v, const std::string& instruction, const std::string& name) {
    return run_travel({"navigate", "--data", world.string(), "--scan", s, "--start", v, instruction}, dir.file(name));
  };
  const auto no_scan = ask("no-such-scan", start, "go to the kitchen", "a");
  EXPECT_EQ(no_scan.status, 2);
  EXPECT_NE(no_scan.output().find("--scan: no scan 'no-such-scan'"), std::string::npos) << no_scan.output();
  const auto no_start = ask(scan, "nowhere", "go to the kitchen", "b");
  EXPECT_EQ(no_start.status, 2);
  EXPECT_NE(no_start.output().find("--start: 'nowhere' is not a viewpoint of scan " + scan), std::string::npos)
      << no_start.output();
  const auto empty = ask(scan, start, "  ", "c");
  EXPECT_EQ(empty.status, 2);
  EXPECT_NE(empty.output().find("the instruction is empty"), std::string::npos) << empty.output();
}

}  // namespace
}  // namespace travel::testing
