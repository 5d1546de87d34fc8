// PhraseMatcher's two ways of matching: all of a request's landmarks at once (grounding) gives
// exactly, to the bit, what each landmark alone gives.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "common/env/world.hpp"
#include "common/text/phrase_matcher.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/tiny_text_scene.hpp"

namespace travel {
namespace {

namespace fs = std::filesystem;

void expect_same_as_one_by_one(const PhraseMatcher& matcher, const Scene& scene, const std::vector<std::string>& landmarks,
                               const std::vector<ViewpointId>& nodes) {
  const auto together = matcher.match(scene, landmarks, nodes);
  ASSERT_EQ(together.size(), landmarks.size());
  for (size_t l = 0; l < landmarks.size(); ++l) {
    const auto alone = matcher.match(scene, landmarks[l], nodes);
    ASSERT_EQ(together[l].size(), alone.size());
    for (size_t n = 0; n < alone.size(); ++n) {
      EXPECT_EQ(together[l][n].similarity, alone[n].similarity) << landmarks[l] << " at " << nodes[n];
      EXPECT_EQ(together[l][n].support, alone[n].support) << landmarks[l] << " at " << nodes[n];
    }
  }
}

TEST(PhraseMatcher, LandmarksTogetherMatchAsEachAloneOnATinyScene) {
  testing::TempDir dir;
  const fs::path vectors = dir.file("vectors.bin");
  testing::write_tiny_word_vectors(vectors);
  EmbeddedTextOptions options;
  options.word_vectors = vectors;
  const PhraseMatcher matcher(options);
  const auto scene = testing::tiny_text_scene("a kitchen with a stove", /*stop_word_caption=*/true);
  // Exact lemmas, near words, a word without a vector, stop words only, nothing at all: more
  // landmarks than one chunk of four, asked about nodes with and without observations, twice.
  const std::vector<std::string> landmarks{"kitchen", "bed",     "sofa",      "the",  "",
                                           "stoves",  "hallway", "long hall", "cabinet"};
  expect_same_as_one_by_one(matcher, *scene, landmarks, {"a", "b", "c", "d", "c"});
  expect_same_as_one_by_one(matcher, *scene, {"kitchen"}, {"c"});
  expect_same_as_one_by_one(matcher, *scene, {}, {"a"});
  expect_same_as_one_by_one(matcher, *scene, landmarks, {});
  EXPECT_EQ(matcher.match(*scene, std::vector<std::string>{"kitchen"}, {"c"})[0][0].similarity, 1.0);
}

TEST(PhraseMatcher, LandmarksTogetherMatchAsEachAloneOnARealScan) {
  const fs::path data = testing::shared_data_root();
  if (data.empty()) GTEST_SKIP() << "no shared R2R data (set TRAVEL_DATA_ROOT or put it at ../shared/data)";
  EmbeddedTextOptions options;
  options.word_vectors = text::default_word_vectors_path();
  if (!fs::exists(options.word_vectors)) GTEST_SKIP() << "no GloVe vectors at " << options.word_vectors << " (run setup.sh)";
  const World world(DataRoot(data), MapKind::kConnectivity);
  const auto scene = world.scene("8WUmhLawc2A");
  const PhraseMatcher matcher(options);
  const auto& ids = scene->full_graph().ids();
  const std::vector<std::string> landmarks{"kitchen", "wooden table", "stairs", "glass door", "bathroom sink",
                                           "the white couch", "bed"};
  expect_same_as_one_by_one(matcher, *scene, landmarks, ids);
  for (size_t from = 0; from + 3 <= ids.size(); from += 7)
    expect_same_as_one_by_one(matcher, *scene, {landmarks[from % 7], landmarks[(from + 3) % 7]},
                              {ids[from], ids[from + 1], ids[from + 2]});
}

}  // namespace
}  // namespace travel
