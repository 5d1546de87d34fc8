// PhraseMatcher's ways of matching give exactly, to the bit, the same: all of a request's
// landmarks at once (grounding) as each landmark alone, and the whole graph (retrieval, from the
// terms' precomputed whole-graph lists) as each node on its own.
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

// Why the real-scan tests cannot run here (no shared data, no GloVe vectors), or "".
std::string real_scan_missing() {
  if (testing::shared_data_root().empty()) return "no shared R2R data (set TRAVEL_DATA_ROOT or put it at ../shared/data)";
  if (!fs::exists(text::default_word_vectors_path()))
    return "no GloVe vectors at " + text::default_word_vectors_path().string() + " (run setup.sh)";
  return "";
}

// A matcher on the tiny word vectors, written into `dir`.
PhraseMatcher tiny_matcher(const testing::TempDir& dir) {
  const fs::path vectors = dir.file("vectors.bin");
  testing::write_tiny_word_vectors(vectors);
  EmbeddedTextOptions options;
  options.word_vectors = vectors;
  return PhraseMatcher(options);
}

TEST(PhraseMatcher, LandmarksTogetherMatchAsEachAloneOnATinyScene) {
  testing::TempDir dir;
  const PhraseMatcher matcher = tiny_matcher(dir);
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
  if (const std::string missing = real_scan_missing(); !missing.empty()) GTEST_SKIP() << missing;
  const World world(DataRoot(testing::shared_data_root()), MapKind::kConnectivity);
  EmbeddedTextOptions options;
  options.word_vectors = text::default_word_vectors_path();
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

void expect_whole_graph_same_as_node_by_node(const PhraseMatcher& matcher, const Scene& scene,
                                             const std::vector<std::string>& landmarks) {
  const auto& ids = scene.full_graph().ids();
  const std::vector<ViewpointId> copy = ids;  // not the graph's own vector: compared, not recognised
  for (const auto& landmark : landmarks) {
    const auto whole = matcher.match(scene, landmark, ids);
    const auto copied = matcher.match(scene, landmark, copy);
    ASSERT_EQ(whole.size(), ids.size());
    ASSERT_EQ(copied.size(), ids.size());
    for (size_t n = 0; n < ids.size(); ++n) {
      const auto alone = matcher.match(scene, landmark, {ids[n]});
      EXPECT_EQ(whole[n].similarity, alone[0].similarity) << landmark << " at " << ids[n];
      EXPECT_EQ(whole[n].support, alone[0].support) << landmark << " at " << ids[n];
      EXPECT_EQ(copied[n].similarity, alone[0].similarity) << landmark << " at " << ids[n];
      EXPECT_EQ(copied[n].support, alone[0].support) << landmark << " at " << ids[n];
    }
    const auto together = matcher.match(scene, std::vector<std::string>{landmark, "door"}, ids);
    for (size_t n = 0; n < ids.size(); ++n) EXPECT_EQ(together[0][n].similarity, whole[n].similarity);
  }
}

TEST(PhraseMatcher, WholeGraphMatchesAsEachNodeAloneOnATinyScene) {
  testing::TempDir dir;
  const PhraseMatcher matcher = tiny_matcher(dir);
  const auto scene = testing::tiny_text_scene("a kitchen with a stove", /*stop_word_caption=*/true);
  expect_whole_graph_same_as_node_by_node(matcher, *scene, {"kitchen", "sofa", "the", "", "long hall"});
}

TEST(PhraseMatcher, WholeGraphMatchesAsEachNodeAloneOnARealScan) {
  if (const std::string missing = real_scan_missing(); !missing.empty()) GTEST_SKIP() << missing;
  const World world(DataRoot(testing::shared_data_root()), MapKind::kConnectivity);
  EmbeddedTextOptions options;
  options.word_vectors = text::default_word_vectors_path();
  const PhraseMatcher matcher(options);
  expect_whole_graph_same_as_node_by_node(matcher, *world.scene("8WUmhLawc2A"), {"kitchen", "glass door", "bed"});
}

}  // namespace
}  // namespace travel
