#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "common/core/error.hpp"
#include "common/backends/embedded_grounder.hpp"
#include "common/backends/embedded_retriever.hpp"
#include "tests/support/tiny_text_scene.hpp"

namespace travel {
namespace {

// The tiny scene of tests/support/tiny_text_scene.hpp.
class EmbeddedTextBackends : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    vectors_path_ = std::filesystem::temp_directory_path() /
                    ("travel_embedded_text_test_" + std::to_string(::getpid()) + ".bin");
    testing::write_tiny_word_vectors(vectors_path_);
  }
  static void TearDownTestSuite() { std::filesystem::remove(vectors_path_); }

  void SetUp() override {
    scene_ = testing::tiny_text_scene();
    EmbeddedTextOptions options;
    options.word_vectors = vectors_path_;
    options.support_weight = 0.5;  // the scores below: similarity + half the support
    options.graded = false;        // binary cells, the paper's grounding
    matcher_ = std::make_shared<const PhraseMatcher>(options);
  }

  static std::vector<ViewpointId> ids(const std::vector<ScoredNode>& nodes) {
    std::vector<ViewpointId> out;
    for (const auto& n : nodes) out.push_back(n.id);
    return out;
  }

  static inline std::filesystem::path vectors_path_;
  std::unique_ptr<Scene> scene_;
  std::shared_ptr<const PhraseMatcher> matcher_;
};

TEST_F(EmbeddedTextBackends, PhraseSimilarity) {
  EXPECT_DOUBLE_EQ(matcher_->similarity("Bedrooms", "bedroom"), 1.0);  // same lemma
  EXPECT_NEAR(matcher_->similarity("bed", "bedroom"), 0.9 / std::sqrt(0.82), 1e-6);
  EXPECT_NEAR(matcher_->similarity("kitchen", "hallway"), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(matcher_->similarity("sofa", "bedroom"), 0.0);  // no vector for sofa
  EXPECT_DOUBLE_EQ(matcher_->similarity("the", "bedroom"), 0.0);   // nothing left after stop words
  // Averaged phrase: (kitchen + cabinet) = (0, 1.5, -0.866) against kitchen: 1.5 / sqrt(3)
  EXPECT_NEAR(matcher_->similarity("kitchen cabinet", "kitchen"), 1.5 / std::sqrt(3.0), 1e-6);
}

TEST_F(EmbeddedTextBackends, RetrievesByTheLastLandmarkWithSupportBreakingTies) {
  EmbeddedRetriever retriever(matcher_);
  // "kitchen" matches exactly at a (its only source: 1 + 0.5 * 1/1) and at c (1 + 0.5 * 1/2).
  const auto top = retriever.retrieve(*scene_, {"hallway", "kitchen"}, 2);
  ASSERT_EQ(top.size(), 2u);
  EXPECT_EQ(top[0].id, "a");
  EXPECT_DOUBLE_EQ(top[0].score, 1.5);
  EXPECT_EQ(top[1].id, "c");
  EXPECT_DOUBLE_EQ(top[1].score, 1.25);
}

TEST_F(EmbeddedTextBackends, RetrievalTiesGoByAscendingIndexAndKIsClamped) {
  EmbeddedRetriever retriever(matcher_);
  const auto all = retriever.retrieve(*scene_, {"sofa"}, 10);  // no vector: every node scores 0
  EXPECT_EQ(ids(all), (std::vector<ViewpointId>{"a", "b", "c", "d"}));
  EXPECT_TRUE(retriever.retrieve(*scene_, {}, 3).empty());
  EXPECT_TRUE(retriever.retrieve(*scene_, {"bed"}, 0).empty());
}

TEST_F(EmbeddedTextBackends, GroundingIsBinaryAtTheThreshold) {
  EmbeddedGrounder grounder(matcher_);
  const auto a = grounder.ground(*scene_, {"bed", "kitchen", "cabinet"}, {"d", "b", "c", "unseen", "a"});
  const GroundingMatrix expected = {
      {0, 1, 0, 0, 0},  // bed: b's bed and bedroom; nothing at c comes near
      {0, 0, 1, 0, 1},  // kitchen: c's caption, a's object
      {0, 0, 0, 0, 1},  // cabinet: a's object; cos(cabinet, kitchen) = 0.5 stays below 0.6, cos(cabinet, hallway) < 0
  };
  EXPECT_EQ(a, expected);
}

TEST_F(EmbeddedTextBackends, ConfigurableThresholdAndSources) {
  EmbeddedTextOptions strict;
  strict.word_vectors = vectors_path_;
  strict.threshold = 0.999;  // cos(bed, bedroom) = 0.994 no longer counts
  const EmbeddedGrounder strict_grounder(std::make_shared<const PhraseMatcher>(strict));
  EXPECT_EQ(strict_grounder.ground(*scene_, {"bedroom"}, {"b"}), (GroundingMatrix{{1}}));
  EXPECT_EQ(strict_grounder.ground(*scene_, {"bed"}, {"b", "c"}), (GroundingMatrix{{1, 0}}));

  EmbeddedTextOptions captions_only = strict;
  captions_only.threshold = 0.6;
  captions_only.use_objects = false;
  const EmbeddedGrounder captions_grounder(std::make_shared<const PhraseMatcher>(captions_only));
  EXPECT_EQ(captions_grounder.ground(*scene_, {"kitchen"}, {"a", "c"}), (GroundingMatrix{{0, 1}}));
}

TEST_F(EmbeddedTextBackends, ConcurrentCallsAgree) {
  EmbeddedRetriever retriever(matcher_);
  const auto expected = ids(retriever.retrieve(*scene_, {"bedroom"}, 4));
  std::vector<std::thread> threads;
  std::vector<int> agreed(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 100; ++i) agreed[t] += ids(retriever.retrieve(*scene_, {"bedroom"}, 4)) == expected;
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(agreed, (std::vector<int>(4, 100)));
  EXPECT_EQ(expected.front(), "b");
}

TEST_F(EmbeddedTextBackends, MissingWordVectorsNameTheFile) {
  EmbeddedTextOptions options;
  options.word_vectors = "/nonexistent/vectors.bin";
  try {
    PhraseMatcher matcher(options);
    FAIL() << "expected travel::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/vectors.bin"), std::string::npos);
  }
}

}  // namespace
}  // namespace travel
