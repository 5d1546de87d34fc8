// A run's options as one thing: the built-in defaults are configs/local.yaml's, one value has
// one spelling, where a host reaches its model server does not count, each stage reads its own.
#include <gtest/gtest.h>

#include "common/pipeline/run_options.hpp"
#include "common/core/error.hpp"
#include "common/services/options_check.hpp"
#include "common/net/service_error.hpp"

namespace travel {
namespace {

OptionEntries options_of(const std::string& yaml) { return run_options(parse_config(yaml, "test.yaml")); }

TEST(RunOptions, TheBuiltInDefaultsAreThoseOfConfigsLocalYaml) {
  const OptionEntries defaults = options_of("");
  const OptionEntries local = run_options(load_config(resolve_project_file("configs/local.yaml")));
  EXPECT_EQ(describe_differences(defaults, local), "");
  EXPECT_EQ(options_digest(defaults), options_digest(local));
  // A config of services only (the README's across-hosts one) runs the same method.
  EXPECT_EQ(options_digest(options_of("services: {window: 64}")), options_digest(local));
}

TEST(RunOptions, ConfigsPaperYamlStatesWhatDiffers) {
  const OptionEntries paper = run_options(load_config(resolve_project_file("configs/paper.yaml")));
  EXPECT_EQ(paper.at("method.hypotheses"), "top_k");
  EXPECT_EQ(paper.at("method.ranking"), "alignment");
  EXPECT_EQ(paper.at("backends.grounding.graded"), "false");
  EXPECT_EQ(paper.at("backends.retrieval.support_weight"), "0.5");
}

TEST(RunOptions, OneValueHasOneSpelling) {
  EXPECT_EQ(options_of("backends: {grounding: {kind: embedded, threshold: 0.60, graded: yes}}"), options_of(""));
  const std::string vlm = "backends: {grounding: {kind: vlm, model: m, temperature: ";
  EXPECT_EQ(options_of(vlm + "0}}"), options_of(vlm + "0.0}}"));
  EXPECT_NE(options_of(vlm + "0}}"), options_of(vlm + "0.2}}"));
}

TEST(RunOptions, WhereAHostReachesItsModelDoesNotCount) {
  const auto a = options_of("backends: {grounding: {kind: vlm, model: gpt-4o, base_url: http://a:1/v1, max_concurrency: 8,"
                            " timeout_s: 60, cache: /a/cache.sqlite, image_root: /a/panos}}");
  const auto b = options_of("backends: {grounding: {kind: vlm, model: gpt-4o, base_url: http://b:2/v1, retries: 9}}");
  EXPECT_EQ(a, b);
  EXPECT_EQ(describe_differences(a, options_of("backends: {grounding: {kind: vlm, model: qwen}}")),
            "backends.grounding.model is gpt-4o here, qwen in the run");
}

TEST(RunOptions, EachStageReadsItsOwn) {
  const auto run = options_of("");
  const auto grounding = stage_options(run, "grounding");
  EXPECT_EQ(grounding.count("backends.grounding.threshold"), 1u);
  EXPECT_EQ(grounding.count("method.ranking"), 0u);
  EXPECT_EQ(grounding.count("map"), 0u);
  const auto paths = stage_options(run, "paths");
  EXPECT_EQ(paths, (OptionEntries{{"map", "connectivity"},
                                  {"method.hypotheses", "all_nodes"},
                                  {"method.max_hops", "7"},
                                  {"method.routes", "metres"}}));
  // The alignment worker does not care about a grounding worker's threshold, and vice versa.
  const auto other = options_of("backends: {grounding: {threshold: 0.5}}");
  EXPECT_EQ(stage_options(other, "alignment"), stage_options(run, "alignment"));
  EXPECT_NE(stage_options(other, "retrieval"), stage_options(run, "retrieval"));
}

TEST(RunOptions, TheLengthPriorsTaskIsTheAlignmentWorkersAndOnlyWhenNotR2R) {
  const auto r2r = options_of("method: {length_prior_from: r2r}");
  EXPECT_EQ(r2r.count("method.length_prior_from"), 0u);  // the digest of every earlier run is kept
  EXPECT_EQ(options_digest(r2r), options_digest(options_of("")));
  const auto reverie = options_of("method: {length_prior_from: reverie}");
  EXPECT_EQ(reverie.at("method.length_prior_from"), "reverie");
  EXPECT_EQ(stage_options(reverie, "alignment").at("method.length_prior_from"), "reverie");
  EXPECT_EQ(stage_options(reverie, "grounding"), stage_options(r2r, "grounding"));
}

TEST(RunOptions, AWorkerWithOtherOptionsRefusesNamingItsKeys) {
  const auto run = stage_options(options_of(""), "grounding");
  const auto mine = stage_options(options_of("backends: {grounding: {threshold: 0.5, graded: false}}"), "grounding");
  EXPECT_NO_THROW(services::require_same_options(options_digest(run), run, run, "w"));
  EXPECT_NO_THROW(services::require_same_options("", run, mine, "w"));  // unset: not checked
  try {
    services::require_same_options(options_digest(run), run, mine, "travel-grounding on b");
    FAIL() << "expected FAILED_PRECONDITION";
  } catch (const net::ServiceError& e) {
    EXPECT_EQ(e.code(), v1::STATUS_CODE_FAILED_PRECONDITION);
    EXPECT_EQ(std::string(e.what()),
              "travel-grounding on b was started with other options than the run: backends.grounding.graded is false "
              "here, true in the run; backends.grounding.threshold is 0.5 here, 0.6 in the run (start it with the "
              "run's config)");
  }
}

}  // namespace
}  // namespace travel
