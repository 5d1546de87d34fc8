// Per-episode model usage: counts reach the episode that made them and no other (thread-local
// sinks, parallel_for helpers included), survive a failed episode, travel through the
// EpisodeResult message, and add up in summary.json; and the grounding counts (naive cells
// against calls sent), which are deterministic.
#include <gtest/gtest.h>

#include <thread>

#include "tests/support/paper_method.hpp"
#include "common/core/error.hpp"
#include "common/eval/result_json.hpp"
#include "common/eval/summary.hpp"
#include "common/model_client/parallel_for.hpp"
#include "common/pipeline/episode_meter.hpp"
#include "common/pipeline/run_episodes.hpp"
#include "common/services/codec.hpp"
#include "tests/support/line_world.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

using model::CallCounters;

TEST(ModelUsage, EachThreadsCountsGoToItsOwnMeterByStage) {
  CallCounters grounding("grounding"), landmarks("landmarks");
  constexpr int kPerThread = 20000;
  EpisodeUsage first, second;
  const auto work = [&](EpisodeUsage& out, int extra) {
    EpisodeMeter meter;
    for (int i = 0; i < kPerThread + extra; ++i) grounding.add(&CallCounters::calls);
    landmarks.add(&CallCounters::prompt_tokens, 7 + extra);
    out = meter.usage();
  };
  std::thread other(work, std::ref(second), 5);
  work(first, 0);
  other.join();
  EXPECT_EQ(grounding.calls, 2 * kPerThread + 5);  // the run-wide counters see both
  EXPECT_EQ(first.stage("grounding").calls, kPerThread);
  EXPECT_EQ(second.stage("grounding").calls, kPerThread + 5);
  EXPECT_EQ(first.stage("landmarks").prompt_tokens, 7);
  EXPECT_EQ(second.stage("landmarks").prompt_tokens, 12);
  EXPECT_EQ(first.total().calls, kPerThread);
  EXPECT_EQ(first.stages.size(), 2u);

  // Without a meter, counts go to the backend's counters only.
  grounding.add(&CallCounters::calls);
  EXPECT_EQ(grounding.calls, 2 * kPerThread + 6);
  EXPECT_EQ(model::UsageScope::current(), nullptr);
}

TEST(ModelUsage, ParallelForHelpersCountForTheCallersEpisodeAndScopesNest) {
  CallCounters grounding("grounding");
  EpisodeMeter outer;
  {
    EpisodeMeter inner;
    model::parallel_for(64, 8, [&](size_t) {
      grounding.add(&CallCounters::http_requests);
      grounding.add(&CallCounters::calls);
    });
    EXPECT_EQ(inner.usage().stage("grounding").calls, 64);
    EXPECT_EQ(inner.usage().stage("grounding").http_requests, 64);
  }
  grounding.add(&CallCounters::cache_hits);  // the outer meter is current again
  EXPECT_EQ(outer.usage().stage("grounding").calls, 0);
  EXPECT_EQ(outer.usage().stage("grounding").cache_hits, 1);
}

// A scan "line" of four viewpoints a - b - c - d. The retriever's goals b, c, d give the
// hypotheses a-b, a-b-c, a-b-c-d: 2 + 3 + 4 = 9 path nodes, 4 distinct.
class GroundingCounts : public ::testing::Test {
 protected:
  struct Landmarks : LandmarkExtractor {
    std::vector<std::string> extract(const std::string&) const override { return {"hallway", "kitchen"}; }
  };
  struct Goals : Retriever {
    std::vector<ScoredNode> retrieve(const Scene&, const std::vector<std::string>&, int k) const override {
      std::vector<ScoredNode> goals{{"b", 0.9}, {"c", 0.8}, {"d", 0.7}};
      goals.resize(std::min<size_t>(goals.size(), k));
      return goals;
    }
  };
  // Asks no model: every cell 0.
  struct Offline : Grounder {
    GroundingMatrix ground(const Scene&, const std::vector<std::string>& landmarks,
                           const std::vector<ViewpointId>& nodes) const override {
      return GroundingMatrix(landmarks.size(), std::vector<double>(nodes.size(), 0.0));
    }
  };
  // Plays a VLM grounder behind a cache holding node "a": one request per other node.
  struct Vlm : Grounder {
    GroundingMatrix ground(const Scene&, const std::vector<std::string>& landmarks,
                           const std::vector<ViewpointId>& nodes) const override {
      model::parallel_for(nodes.size(), 2, [&](size_t j) {
        if (nodes[j] == "a") {
          counters.add(&CallCounters::cache_hits);
          return;
        }
        counters.add(&CallCounters::cache_misses);
        counters.add(&CallCounters::http_requests);
        counters.add(&CallCounters::calls);
        counters.add(&CallCounters::prompt_tokens, 100);
      });
      if (fail) throw Error("no panorama for viewpoint d");
      return GroundingMatrix(landmarks.size(), std::vector<double>(nodes.size(), 1.0));
    }
    mutable CallCounters counters{"grounding"};
    bool fail = false;
  };

  void SetUp() override {
    const std::vector<std::string> ids{"a", "b", "c", "d"};
    dir_.write("data/mp3d/connectivity/line_connectivity.json", testing::line_connectivity_json(ids));
  }

  std::vector<Episode> episodes(int n) const {
    std::vector<Episode> out;
    for (int i = 0; i < n; ++i) {
      Episode e;
      e.id = std::to_string(i) + "_0";
      e.scan = "line";
      e.instruction = "Walk down the hallway into the kitchen.";
      e.reference = {"a", "b", "c"};
      out.push_back(e);
    }
    return out;
  }

  std::vector<EpisodeResult> run(const Grounder& grounder, int episode_count, int top_k = 3) const {
    World world(DataRoot(dir_.path() / "data"), MapKind::kConnectivity);
    MethodOptions options = testing::paper_method();
    options.top_k = top_k;
    options.lazy_grounding = false;  // every distinct node (grounding_schedule_test covers lazy rounds)
    const InProcessPipeline pipeline(world, {&landmarks_, &goals_, &grounder, nullptr}, options);
    return run_episodes(pipeline, episodes(episode_count), 2);
  }

  testing::TempDir dir_;
  Landmarks landmarks_;
  Goals goals_;
};

TEST_F(GroundingCounts, AnOfflineGrounderCountsOneCallPerDistinctNode) {
  const auto results = run(Offline(), 3);
  for (const auto& r : results) {
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_EQ(r.hypotheses.size(), 3u);
    EXPECT_EQ(r.grounding_cells_naive(), 18);  // (2 + 3 + 4) path nodes x 2 landmarks
    EXPECT_EQ(r.grounding_nodes(), 4);
    EXPECT_EQ(r.grounding_calls(), 4);         // what a VLM grounder would have been asked
    EXPECT_TRUE(r.usage.stages.empty());       // no model was asked
    const auto j = result_to_json(r)["usage"];
    EXPECT_EQ(j["grounding_cells_naive"], 18);
    EXPECT_EQ(j["grounding_calls"], 4);
    EXPECT_EQ(j["calls"], 0);
    EXPECT_EQ(j["landmark_fallback"], false);
  }
  const Summary s = summarize(results, 3, 0.87);
  EXPECT_EQ(s.usage.grounding_cells_naive, 54);
  EXPECT_EQ(s.usage.grounding_calls, 12);
  const auto j = summary_to_json(s);
  EXPECT_EQ(j["overall"]["grounding_cells_naive"], 54);
  EXPECT_EQ(j["overall"]["grounding_calls"], 12);
  EXPECT_EQ(j["per_scan"]["line"]["grounding_cells_naive"], 54);
  EXPECT_EQ(j["per_scan"]["line"]["grounding_calls"], 12);
  EXPECT_EQ(j["usage"]["per_scan"]["line"]["grounding_nodes"], 12);
  EXPECT_EQ(j["usage"]["calls"], 0);
  EXPECT_NE(summary_to_markdown(s).find("| **overall** | 3 | 54 | 12 | 4.50 | 0 | 0 | 0 | 0 | 0 |"), std::string::npos)
      << summary_to_markdown(s);
}

TEST_F(GroundingCounts, AModelGrounderCountsTheCallsItSentNotTheCacheHits) {
  const Vlm grounder;
  const auto results = run(grounder, 4);
  for (const auto& r : results) {
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(r.grounding_cells_naive(), 18);
    EXPECT_EQ(r.grounding_nodes(), 4);
    EXPECT_EQ(r.grounding_calls(), 3);  // a came from the cache
    const auto g = r.usage.stage("grounding");
    EXPECT_EQ(g.calls, 3);
    EXPECT_EQ(g.cache_hits, 1);
    EXPECT_EQ(g.prompt_tokens, 300);
    EXPECT_EQ(r.usage.stages.size(), 1u);
  }
  EXPECT_EQ(grounder.counters.calls, 12);
  const Summary s = summarize(results, 3, 0.87);
  EXPECT_EQ(s.usage.grounding_calls, 12);
  const auto j = summary_to_json(s)["usage"];
  EXPECT_EQ(j["calls"], 12);
  EXPECT_EQ(j["cache_hits"], 4);
  EXPECT_EQ(j["stages"]["grounding"]["prompt_tokens"], 1200);
  EXPECT_EQ(j["episodes"], 4);
}

TEST_F(GroundingCounts, AFailedEpisodeKeepsWhatItsCallsCost) {
  Vlm grounder;
  grounder.fail = true;
  const auto results = run(grounder, 1);
  ASSERT_FALSE(results[0].ok());
  EXPECT_EQ(results[0].usage.stage("grounding").calls, 3);
  EXPECT_EQ(results[0].grounding_cells_naive(), 0);  // nothing was grounded in the end
  const Summary s = summarize(results, 3, 0.87);
  EXPECT_EQ(s.errors, 1);
  EXPECT_EQ(summary_to_json(s)["usage"]["calls"], 3);
  EXPECT_EQ(summary_to_json(s)["usage"]["per_scan"]["line"]["calls"], 3);
}

TEST_F(GroundingCounts, OneHypothesisHasNothingToShare) {
  const auto results = run(Offline(), 1, /*top_k=*/1);
  ASSERT_TRUE(results[0].ok()) << results[0].error;
  EXPECT_EQ(results[0].grounding_cells_naive(), 4);  // a-b x 2 landmarks
  EXPECT_EQ(results[0].grounding_calls(), 2);
}

TEST(ModelUsage, UsageTravelsInTheEpisodeResultMessage) {
  EpisodeResult r;
  r.episode.id = "7_1";
  r.episode.scan = "s";
  r.episode.reference = {"a"};
  r.landmarks = {"hallway"};
  r.hypotheses = {{"b", 0.5, {"a", "b"}}};
  r.grounding = {{{1, 0}}};
  r.usage.stages["landmarks"].calls = 1;
  r.usage.stages["landmarks"].fallbacks = 1;
  r.usage.stages["grounding"] = {.calls = 2, .http_requests = 3, .retries = 1, .failures = 0, .prompt_tokens = 40,
                                 .completion_tokens = 6, .cache_hits = 1, .cache_misses = 2, .malformed_replies = 1,
                                 .fallbacks = 0};
  r.count_grounding(2, 2);  // "a" and "b", of the one path a -> b
  const v1::EpisodeResult m = services::to_proto(r, 3);
  v1::EpisodeResult parsed;
  ASSERT_TRUE(parsed.ParseFromString(m.SerializeAsString()));
  const EpisodeResult back = services::from_proto(parsed);
  EXPECT_EQ(usage_to_json(back), usage_to_json(r));
  EXPECT_TRUE(back.usage.landmark_fallback());
  EXPECT_EQ(back.grounding_cells_naive(), 2);
  EXPECT_EQ(back.grounding_calls(), 2);
  EXPECT_EQ(usage_to_json(back)["stages"]["grounding"]["completion_tokens"], 6);
  EXPECT_EQ(usage_to_json(back)["landmark_fallback"], true);
}

TEST(ModelUsage, EveryCounterHasItsOwnProtoFieldAndJsonKey) {
  const auto* calls = v1::EpisodeResult::ModelCalls::descriptor();
  EXPECT_EQ(static_cast<size_t>(calls->field_count()), std::size(model::kCallCountFields))
      << "a ModelCalls field no counter fills, or a counter the wire drops";
  EpisodeResult r;
  r.episode.id = "7_1";
  r.episode.scan = "s";
  r.episode.reference = {"a"};
  int64_t distinct = 1;
  for (const auto& f : model::kCallCountFields) r.usage.stages["rating"].*f.value = distinct++;
  const EpisodeResult back = services::from_proto(services::to_proto(r, 1));
  for (const auto& f : model::kCallCountFields)
    EXPECT_EQ(back.usage.stages.at("rating").*f.value, r.usage.stages.at("rating").*f.value) << f.name;
  const auto json = model::to_json(r.usage.stages.at("rating"));
  EXPECT_EQ(json.size(), std::size(model::kCallCountFields));
  EXPECT_EQ(json["calls"], 1);
  EXPECT_DOUBLE_EQ(json["cost_usd"].get<double>(), 11e-9);
  CallCounters counters("rating");
  for (const auto counter : model::kCounterOfField) counters.add(counter, 5);
  model::CallCountersSnapshot sum = counters.snapshot();
  sum += r.usage.stages.at("rating");
  distinct = 1;
  for (const auto& f : model::kCallCountFields) EXPECT_EQ(sum.*f.value, 5 + distinct++) << f.name;
  EXPECT_FALSE(sum.empty());
  EXPECT_TRUE(model::CallCountersSnapshot{}.empty());
}

}  // namespace
}  // namespace travel
