// Lazy grounding (common/pipeline/grounding_schedule.hpp): the same choice, tie breaks and
// kept hypotheses as grounding everything, for fewer grounded nodes. Checked on random
// hypothesis trees against full grounding, on a worked example of the tie rule, and on the
// paper's five val-seen scans with the embedded backends (the Performance issue's target:
// at least 3x fewer calls than the naive cell count).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include "tests/support/paper_method.hpp"
#include "common/config/config.hpp"
#include "common/core/cache_file.hpp"
#include "common/core/error.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/eval/result_json.hpp"
#include "common/method/selection.hpp"
#include "common/pipeline/grounding_schedule.hpp"
#include "common/pipeline/run_episodes.hpp"
#include "common/backends/backend_factory.hpp"
#include "tests/support/temp_dir.hpp"
#include "common/pipeline/prepare_method.hpp"
#include "common/pipeline/ranking.hpp"

namespace travel {
namespace {

using Answers = std::map<ViewpointId, std::vector<double>>;

// Runs the schedule to the end with `answers` as the grounder; the nodes it grounded.
size_t ground_all_rounds(GroundingSchedule& schedule, const Answers& answers, size_t landmarks) {
  size_t rounds = 0;
  for (auto round = schedule.next_round(); !round.empty(); round = schedule.next_round(), ++rounds) {
    GroundingMatrix columns(landmarks, std::vector<double>(round.size()));
    for (size_t j = 0; j < round.size(); ++j)
      for (size_t i = 0; i < landmarks; ++i) columns[i][j] = answers.at(round[j])[i];
    schedule.record(round, columns);
  }
  return rounds;
}

// The result matrices of every hypothesis.
std::vector<GroundingMatrix> all_result_matrices(const GroundingSchedule& schedule) {
  std::vector<size_t> all(schedule.hypotheses().size());
  std::iota(all.begin(), all.end(), 0);
  return schedule.result_matrices(all);
}

struct Outcome {
  std::vector<double> scores;
  std::vector<int> chosen;
  std::vector<GroundingMatrix> matrices;  // the result's
  size_t grounded = 0;
};

Outcome rank(const std::vector<Hypothesis>& hypotheses, const Answers& answers, size_t landmarks,
             const MethodOptions& options, const std::string& instruction) {
  GroundingSchedule schedule(hypotheses, landmarks, instruction, options);
  ground_all_rounds(schedule, answers, landmarks);
  const Alignment a = rank_hypotheses(path_features(hypotheses), schedule.ranking_matrices(), instruction, options, "ep_0");
  return {a.scores, a.chosen, all_result_matrices(schedule), schedule.grounded().size()};
}

// Hypotheses as shortest paths of a random tree rooted at "s" (they share prefixes as the
// shortest routes of one start do), each node's column drawn at random: binary, or graded with many zeros.
struct RandomEpisode {
  std::vector<Hypothesis> hypotheses;
  Answers answers;
  size_t landmarks = 0;
};

RandomEpisode random_episode(std::mt19937_64& rng, bool graded) {
  RandomEpisode e;
  e.landmarks = 1 + rng() % 5;
  const size_t nodes = 2 + rng() % 25;
  std::vector<Path> paths{{"s"}};
  for (size_t n = 1; n < nodes; ++n) {
    Path p = paths[rng() % paths.size()];
    p.push_back("n" + std::to_string(n));
    paths.push_back(p);
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& p : paths)
    for (const auto& vp : p) {
      if (e.answers.count(vp)) continue;
      auto& column = e.answers[vp];
      for (size_t i = 0; i < e.landmarks; ++i) {
        const double u = unit(rng);
        column.push_back(graded ? (u < 0.5 ? 0.0 : unit(rng)) : (u < 0.6 ? 1.0 : 0.0));
      }
    }
  const size_t count = 1 + rng() % std::min<size_t>(paths.size() - 1, 12);
  std::vector<size_t> pick(paths.size() - 1);
  std::iota(pick.begin(), pick.end(), 1);
  std::shuffle(pick.begin(), pick.end(), rng);
  for (size_t k = 0; k < count; ++k) {
    Hypothesis h;
    h.path = paths[pick[k]];
    h.goal = h.path.back();
    h.goal_score = unit(rng);
    h.first_turn_deg = unit(rng) * 360.0 - 180.0;
    h.rise = unit(rng) < 0.2 ? 3.0 : 0.0;
    e.hypotheses.push_back(h);
  }
  return e;
}

void expect_same_outcome(const MethodOptions& options, const char* instruction, uint64_t seed, bool graded,
                         size_t& lazy_nodes, size_t& full_nodes) {
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 400; ++trial) {
    const RandomEpisode e = random_episode(rng, graded);
    MethodOptions full = options;
    full.lazy_grounding = false;
    const Outcome a = rank(e.hypotheses, e.answers, e.landmarks, full, instruction);
    const Outcome b = rank(e.hypotheses, e.answers, e.landmarks, options, instruction);
    ASSERT_EQ(a.chosen, b.chosen) << "trial " << trial;
    EXPECT_LE(b.grounded, a.grounded);
    lazy_nodes += b.grounded;
    full_nodes += a.grounded;
    // What is kept and written is the same: every hypothesis that reaches the bar is exact.
    EpisodeResult ra, rb;
    ra.hypotheses = rb.hypotheses = e.hypotheses;
    ra.scores = a.scores, ra.chosen = a.chosen, ra.grounding = a.matrices;
    rb.scores = b.scores, rb.chosen = b.chosen, rb.grounding = b.matrices;
    if (options.hypotheses == HypothesisMode::kAllNodes) {
      keep_best_hypotheses(ra, options.keep_hypotheses);
      keep_best_hypotheses(rb, options.keep_hypotheses);
      ASSERT_EQ(ra.scores, rb.scores) << "trial " << trial;
      ASSERT_EQ(ra.grounding, rb.grounding) << "trial " << trial;
    }
    // An unfinished hypothesis is ranked by its bound, which is at least its exact score
    // and below the chosen one's.
    for (size_t h = 0; h < e.hypotheses.size(); ++h) {
      EXPECT_GE(b.scores[h], a.scores[h]);
      if (b.scores[h] != a.scores[h] && !b.chosen.empty()) {
        EXPECT_LT(b.scores[h], b.scores[b.chosen[0]]);
      }
    }
  }
}

TEST(GroundingSchedule, PanoToLandChoosesAsFullGroundingDoesOnRandomTrees) {
  MethodOptions options = testing::paper_method();
  size_t lazy = 0, full = 0;
  expect_same_outcome(options, "", 7, false, lazy, full);
  expect_same_outcome(options, "", 8, true, lazy, full);
  EXPECT_LT(lazy, full);
}

TEST(GroundingSchedule, CombinedRankingChoosesAndKeepsAsFullGroundingDoes) {
  MethodOptions options = testing::paper_method();
  options.ranking = Ranking::kCombined;
  options.hypotheses = HypothesisMode::kAllNodes;
  options.keep_hypotheses = 3;
  options.weights[kPenultimateTerm] = 0.25;
  std::vector<Episode> train;
  for (int i = 0; i < 50; ++i) {
    Episode e;
    for (int w = 0; w < 5 + i % 40; ++w) e.instruction += "word ";
    e.reference = Path(2 + i % 6, "x");
    train.push_back(e);
  }
  options.length_prior = std::make_shared<const LengthPrior>(LengthPrior::fit(train));
  size_t lazy = 0, full = 0;
  expect_same_outcome(options, "Turn left, walk up the stairs past the sofa and stop in the kitchen.", 9, true, lazy, full);
  for (size_t round_nodes : {4, 16}) {
    options.lazy_round_nodes = static_cast<int>(round_nodes);
    expect_same_outcome(options, "Go down the stairs to the bedroom.", 10 + round_nodes, true, lazy, full);
  }
  EXPECT_LT(lazy, full);
}

// A grounder that answers only part of each round (the first node) leaves hypotheses the
// round took unfinished; they wait again and the end is what grounding everything gives.
TEST(GroundingSchedule, RoundsAnsweredInPartsEndAsFullGroundingDoes) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const RandomEpisode e = random_episode(rng, trial % 2 == 1);
    MethodOptions options = testing::paper_method();
    options.lazy_round_nodes = 1 + trial % 5;
    GroundingSchedule schedule(e.hypotheses, e.landmarks, "", options);
    for (auto round = schedule.next_round(); !round.empty(); round = schedule.next_round()) {
      GroundingMatrix first(e.landmarks, std::vector<double>(1));
      for (size_t i = 0; i < e.landmarks; ++i) first[i][0] = e.answers.at(round[0])[i];
      schedule.record({round[0]}, first);
    }
    const Alignment parts = rank_hypotheses(path_features(e.hypotheses), schedule.ranking_matrices(), "", options, "ep_0");
    MethodOptions full = options;
    full.lazy_grounding = false;
    const Outcome everything = rank(e.hypotheses, e.answers, e.landmarks, full, "");
    ASSERT_EQ(parts.chosen, everything.chosen) << "trial " << trial;
    for (int c : parts.chosen) EXPECT_EQ(parts.scores[c], everything.scores[c]) << "trial " << trial;
  }
}

// Two landmarks; h0 = s-a, h1 = s-b, h2 = s-b-c. s sees landmark 1, a landmark 2, so h0
// scores 2/2 = 1 after the first round. h1 could still tie (b unknown: bound 1), so it is
// grounded: b sees nothing, h1 = 1/2. h2 then cannot reach 1 (at most 2/3): c is never asked.
TEST(GroundingSchedule, AHypothesisThatCouldTieIsGroundedOneThatCannotIsNot) {
  const std::vector<Hypothesis> hypotheses{{"a", 0.9, {"s", "a"}}, {"b", 0.8, {"s", "b"}}, {"c", 0.7, {"s", "b", "c"}}};
  const Answers answers{{"s", {1, 0}}, {"a", {0, 1}}, {"b", {0, 0}}, {"c", {1, 1}}};
  MethodOptions options = testing::paper_method();
  GroundingSchedule schedule(hypotheses, 2, "", options);
  EXPECT_TRUE(schedule.lazy());
  EXPECT_EQ(schedule.next_round(), (std::vector<ViewpointId>{"s", "a"}));  // all bounds 1: the first
  schedule.record({"s", "a"}, {{1, 0}, {0, 1}});
  EXPECT_EQ(schedule.next_round(), (std::vector<ViewpointId>{"b"}));
  schedule.record({"b"}, {{0}, {0}});
  EXPECT_TRUE(schedule.next_round().empty());
  EXPECT_EQ(schedule.grounded(), (std::vector<ViewpointId>{"s", "a", "b"}));
  const auto written = all_result_matrices(schedule);
  EXPECT_TRUE(std::isnan(written[2][0][2]));
  EXPECT_EQ(written[2][0][1], 0.0);
  EXPECT_EQ(schedule.ranking_matrices()[2][1][2], 1.0);
  // A subset of the written matrices, and the cells the ranking matrices are cut from: per
  // landmark, nodes s, a, b, c (never grounded: 1).
  const auto some = schedule.result_matrices({2, 0});
  ASSERT_EQ(some.size(), 2u);
  EXPECT_TRUE(std::isnan(some[0][0][2]));
  EXPECT_EQ(some[0][0][1], written[2][0][1]);
  EXPECT_EQ(some[1], written[0]);
  EXPECT_THROW(schedule.result_matrices({3}), Error);
  EXPECT_EQ(schedule.ranking_cells(), (std::vector<double>{1, 0, 0, 1, 0, 1, 0, 1}));
  const Outcome lazy = rank(hypotheses, answers, 2, options, "");
  EXPECT_EQ(lazy.scores, (std::vector<double>{1.0, 0.5, 2.0 / 3.0}));

  MethodOptions everything = options;
  everything.lazy_grounding = false;
  GroundingSchedule full(hypotheses, 2, "", everything);
  EXPECT_FALSE(full.lazy());
  EXPECT_EQ(full.next_round(), (std::vector<ViewpointId>{"s", "a", "b", "c"}));
}

// A table names each node once; a goal that is on no path (the table allows it) is never
// grounded, lazily or not.
TEST(GroundingSchedule, FromATableGroundsThePathNodesOnly) {
  const std::vector<Hypothesis> hypotheses{{"a", 0.9, {"s", "a"}}, {"x", 0.8, {"s", "b"}}};
  HypothesisTable table = HypothesisTable::of(hypotheses);
  ASSERT_EQ(table.nodes, (std::vector<ViewpointId>{"s", "a", "b", "x"}));
  MethodOptions everything = testing::paper_method();
  everything.lazy_grounding = false;
  GroundingSchedule full(table, 1, "", everything);
  EXPECT_EQ(full.next_round(), (std::vector<ViewpointId>{"s", "a", "b"}));
  full.record({"s", "a", "b"}, {{1, 1, 0}});
  EXPECT_TRUE(full.next_round().empty());
  EXPECT_EQ(full.hypotheses().size(), 2u);
  GroundingSchedule lazy(std::move(table), 1, "", testing::paper_method());
  const Answers answers{{"s", {1}}, {"a", {1}}, {"b", {0}}};
  ground_all_rounds(lazy, answers, 1);
  for (const auto& node : lazy.grounded()) EXPECT_NE(node, "x");
}

TEST(GroundingSchedule, ANegativeAlignmentWeightGroundsEverything) {
  MethodOptions options = testing::paper_method();
  options.ranking = Ranking::kCombined;
  options.weights[kAlignmentTerm] = -1.0;
  GroundingSchedule schedule({{"a", 0.9, {"s", "a"}}}, 1, "", options);
  EXPECT_FALSE(schedule.lazy());
  EXPECT_THROW(schedule.record({"x"}, {{1}}), Error);
  EXPECT_THROW(schedule.record({"s"}, {{1, 0}}), Error);
}

// ---- the paper's five val-seen scans, embedded backends ------------------------------------

std::filesystem::path glove_file() {
  const auto file = default_cache_dir() / "glove-6B-100d.bin";
  return std::filesystem::exists(file) ? file : std::filesystem::path();
}

struct FiveScanRun {
  std::vector<EpisodeResult> results;
  int64_t naive = 0, calls = 0;
};

FiveScanRun run_five_scans(const std::string& config_name, bool lazy) {
  Config config = load_config(std::filesystem::path(TRAVEL_SOURCE_DIR) / "configs" / config_name);
  config.data_root = testing::shared_data_root();
  config.method.lazy_grounding = lazy;
  const DataRoot root(config.data_root);
  const std::set<std::string> scans{"8WUmhLawc2A", "JeFG25nYj2p", "mJXqzFtmKg4", "r1Q1Z4BcV1o", "sT4fr6TAbpF"};
  const auto episodes = load_r2r_episodes(root.split("val_seen"), scans);
  World world(root, MapKind::kConnectivity);
  const BackendSet backends = make_backends(config);
  MethodOptions method = config.method;
  prepare_method(method, root, config.cache_dir);
  const InProcessPipeline pipeline(world, backends.view(), method);
  FiveScanRun run;
  run.results = run_episodes(pipeline, episodes, 2);
  for (const auto& r : run.results) {
    run.naive += r.grounding_cells_naive();
    run.calls += r.grounding_calls();
  }
  return run;
}

// Everything but the counts (and, under top_k, the unfinished hypotheses' bounds and cells).
nlohmann::json comparable(const EpisodeResult& r, bool all_nodes) {
  nlohmann::json j = result_to_json(r);
  j.erase("usage");
  if (!all_nodes) {
    j.erase("grounding");
    j.erase("scores");
  }
  return j;
}

void expect_fewer_calls_same_results(const std::string& config_name, bool all_nodes, double min_reduction,
                                     bool lazy_saves) {
  if (glove_file().empty()) GTEST_SKIP() << "no GloVe vectors under " << default_cache_dir() << ": run setup.sh";
  if (testing::shared_data_root().empty()) GTEST_SKIP() << "no shared R2R data (../shared/data or $TRAVEL_DATA_ROOT)";
  const FiveScanRun full = run_five_scans(config_name, false);
  const FiveScanRun lazy = run_five_scans(config_name, true);
  ASSERT_EQ(full.results.size(), 105u);
  ASSERT_EQ(lazy.results.size(), full.results.size());
  for (size_t i = 0; i < full.results.size(); ++i) {
    ASSERT_TRUE(full.results[i].ok()) << full.results[i].error;
    EXPECT_EQ(comparable(full.results[i], all_nodes), comparable(lazy.results[i], all_nodes))
        << config_name << ", episode " << full.results[i].episode.id;
    EXPECT_EQ(full.results[i].grounding_cells_naive(), lazy.results[i].grounding_cells_naive());
  }
  if (lazy_saves)
    EXPECT_LT(lazy.calls, full.calls);
  else
    EXPECT_LE(lazy.calls, full.calls);
  EXPECT_GE(static_cast<double>(lazy.naive) / static_cast<double>(lazy.calls), min_reduction)
      << config_name << ": " << lazy.naive << " naive cells, " << lazy.calls << " calls (" << full.calls
      << " without lazy grounding)";
  std::cout << config_name << ": naive cells " << lazy.naive << ", calls " << full.calls << " without lazy, "
            << lazy.calls << " lazy\n";
}

// The embedded binary grounder (cosine 0.6) fires on most nodes: every episode's best
// hypothesis scores 1, the others can tie until grounded, so lazy grounding saves nothing
// there; one call per distinct node is what beats the naive count.
TEST(LazyGroundingFiveScans, PaperConfigSendsAThirdOfTheNaiveCallsOrFewerWithTheSameResults) {
  expect_fewer_calls_same_results("paper.yaml", false, 3.0, false);
}

TEST(LazyGroundingFiveScans, DefaultConfigSendsAThirdOfTheNaiveCallsOrFewerWithTheSameResults) {
  expect_fewer_calls_same_results("local.yaml", true, 3.0, true);
}

}  // namespace
}  // namespace travel
