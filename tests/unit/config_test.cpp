#include "common/config/config.hpp"

#include <gtest/gtest.h>

#include "common/core/error.hpp"

namespace travel {
namespace {

TEST(Config, DefaultsWhenEmpty) {
  const Config c = parse_config("", "");
  EXPECT_EQ(c.split, "val_seen");
  EXPECT_EQ(c.method.top_k, 3);
  EXPECT_EQ(c.method.repeats, 3);
  EXPECT_EQ(c.landmarks.kind, "embedded");
  EXPECT_EQ(c.services.workers.at("grounding"), 2);
  EXPECT_EQ(c.services.journal_dir, "");  // services::journal_dir_of: <cache_dir>/journals
}

TEST(Config, ReadsFieldsAndBackendOptions) {
  const Config c = parse_config(R"(
split: train
scans: [a, b]
method: {top_k: 5, seed: 9}
backends:
  grounding: {kind: embedded, threshold: 0.7}
services:
  workers: {grounding: 4}
  journal_dir: /var/lib/travel/journals
)", "x.yaml");
  EXPECT_EQ(c.split, "train");
  EXPECT_EQ(c.scans, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(c.method.top_k, 5);
  EXPECT_EQ(c.method.seed, 9u);
  EXPECT_DOUBLE_EQ(c.grounding.options["threshold"].as<double>(), 0.7);
  EXPECT_FALSE(c.grounding.options["kind"]);
  EXPECT_EQ(c.services.workers.at("grounding"), 4);
  EXPECT_EQ(c.services.workers.at("paths"), 1);
  EXPECT_EQ(c.services.journal_dir, "/var/lib/travel/journals");
}

TEST(Config, UnknownKeyIsNamedWithItsPath) {
  try {
    parse_config("method: {topk: 3}", "conf.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("conf.yaml: 'method.topk' is not a known setting"), std::string::npos);
  }
}

TEST(Config, WrongTypeAndBadValuesAreNamed) {
  EXPECT_THROW(parse_config("method: {top_k: many}", "c.yaml"), Error);
  EXPECT_THROW(parse_config("method: {repeats: 0}", "c.yaml"), Error);
  EXPECT_THROW(parse_config("split: [", "c.yaml"), Error);
}

TEST(Config, LazyGroundingIsOnByDefaultAndItsRoundSizeIsChecked) {
  EXPECT_TRUE(parse_config("", "").method.lazy_grounding);
  EXPECT_EQ(parse_config("", "").method.lazy_round_nodes, 8);
  const Config c = parse_config("method: {lazy_grounding: false, lazy_round_nodes: 2}", "c.yaml");
  EXPECT_FALSE(c.method.lazy_grounding);
  EXPECT_EQ(c.method.lazy_round_nodes, 2);
  try {
    parse_config("method: {lazy_round_nodes: 0}", "c.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("method.lazy_round_nodes"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_config("method: {lazy_grounding: maybe}", "c.yaml"), Error);
}

TEST(Config, RoutesAreInMetresUnlessThePaperSaysSteps) {
  EXPECT_EQ(parse_config("", "").method.routes, Routes::kMetres);
  EXPECT_EQ(parse_config("method: {routes: steps}", "c.yaml").method.routes, Routes::kSteps);
  EXPECT_EQ(load_config(std::filesystem::path(TRAVEL_SOURCE_DIR) / "configs/paper.yaml").method.routes, Routes::kSteps);
  try {
    parse_config("method: {routes: hops}", "c.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("method.routes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("metres | steps"), std::string::npos) << e.what();
  }
}

TEST(Config, WaypointsAreNoneByDefaultAndAllNodesOnly) {
  EXPECT_EQ(parse_config("", "").method.waypoints, 0);
  EXPECT_EQ(parse_config("method: {waypoints: 4}", "c.yaml").method.waypoints, 4);
  EXPECT_EQ(load_config(std::filesystem::path(TRAVEL_SOURCE_DIR) / "configs/r4r.yaml").method.waypoints, 4);
  for (const char* text : {"method: {waypoints: -1}", "method: {waypoints: 2, hypotheses: top_k}"}) {
    try {
      parse_config(text, "c.yaml");
      FAIL() << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("method.waypoints"), std::string::npos) << e.what();
    }
  }
}

TEST(Config, ShippedConfigsParse) {
  for (const char* name : {"configs/local.yaml", "configs/paper.yaml", "configs/r4r.yaml", "configs/reverie.yaml",
                           "configs/hand-weighted.yaml"})
    EXPECT_NO_THROW(load_config(std::filesystem::path(TRAVEL_SOURCE_DIR) / name)) << name;
  EXPECT_EQ(load_config(std::filesystem::path(TRAVEL_SOURCE_DIR) / "configs/reverie.yaml").method.length_prior_from,
            Task::kReverie);
}

TEST(Config, TheRerankerIsBuiltInAndCanBeTurnedOff) {
  EXPECT_TRUE(parse_config("", "").method.rerank.active());
  EXPECT_FALSE(parse_config("method: {rerank: {top: 0}}", "c.yaml").method.rerank.active());
  EXPECT_EQ(parse_config("method: {rerank: {top: 5}}", "c.yaml").method.rerank.top, 5);
  for (const char* bad : {"method: {rerank: {top: -1}}", "method: {rerank: {bias: [1, 2]}}",
                          "method: {rerank: {mean: oops}}", "method: {rerank: {units: 4}}"}) {
    try {
      parse_config(bad, "c.yaml");
      FAIL() << bad << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("c.yaml: 'method.rerank"), std::string::npos) << e.what();
    }
  }
}

TEST(Config, LengthPriorFromNamesATask) {
  EXPECT_EQ(parse_config("", "").method.length_prior_from, Task::kR2R);
  EXPECT_EQ(parse_config("method: {length_prior_from: reverie}", "c.yaml").method.length_prior_from, Task::kReverie);
  try {
    parse_config("method: {length_prior_from: r4r}", "c.yaml");
    FAIL() << "r4r accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("method.length_prior_from"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("r2r, reverie"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace travel
