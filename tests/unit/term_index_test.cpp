// The on-disk term index (common/text/term_index.hpp) and the term blocks beside it
// (common/text/term_blocks.hpp): what is written reads back the same, a stale or damaged file
// is never used, and matching with the cache gives the same bits as without it.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "common/core/error.hpp"
#include "common/env/world.hpp"
#include "common/text/phrase_matcher.hpp"
#include "common/text/term_index.hpp"
#include "tests/support/demo_world.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/tiny_text_scene.hpp"

namespace travel {
namespace {

namespace fs = std::filesystem;

class TermIndexCache : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    vectors_path_ = fs::temp_directory_path() / ("travel_term_index_test_" + std::to_string(::getpid()) + ".bin");
    testing::write_tiny_word_vectors(vectors_path_);
  }
  static void TearDownTestSuite() { fs::remove(vectors_path_); }

  // With a caption of stop words only at b: a source without terms.
  static std::unique_ptr<Scene> scene(const std::string& kitchen_caption = "a kitchen with a stove") {
    return testing::tiny_text_scene(kitchen_caption, /*stop_word_caption=*/true);
  }

  PhraseMatcher matcher(const fs::path& cache) const {
    EmbeddedTextOptions options;
    options.word_vectors = vectors_path_;
    options.term_index_dir = cache;
    return PhraseMatcher(options);
  }

  // The files of one kind (".terms" or ".blocks") in `dir`.
  static std::vector<fs::path> files_in(const fs::path& dir, const std::string& extension = ".terms") {
    std::vector<fs::path> out;
    if (fs::exists(dir))
      for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == extension) out.push_back(entry.path());
    return out;
  }

  static void expect_same(const std::vector<PhraseMatcher::NodeMatch>& a, const std::vector<PhraseMatcher::NodeMatch>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].similarity, b[i].similarity) << "node " << i;
      EXPECT_EQ(a[i].support, b[i].support) << "node " << i;
    }
  }

  static inline const fs::path kDemo = testing::demo_root();
  // The demo world copied into `dir`, for a test to change its files.
  static DataRoot copy_of_demo_world(const testing::TempDir& dir) {
    fs::copy(kDemo, dir.path(), fs::copy_options::recursive);
    return DataRoot(dir.path());
  }

  static inline fs::path vectors_path_;
  testing::TempDir dir_;
};

TEST_F(TermIndexCache, WrittenIndexReadsBackTheSame) {
  TermIndex index;
  index.terms = {{"kitchen"}, {"kitchen", "cabinet"}, {}, {"long", "hallway"}};
  index.sources = {{"a", {{0, 1}, {}}}, {"b", {}}, {"c", {{}}}, {"d", {{3}, {2, 0}}}};
  const std::string text = encode_term_index(index, "0123456789abcdef");
  const auto back = decode_term_index(text, "0123456789abcdef");
  ASSERT_TRUE(back);
  EXPECT_EQ(back->terms, index.terms);
  EXPECT_EQ(back->sources, index.sources);
  EXPECT_FALSE(decode_term_index(text, "fedcba9876543210")) << "another key's text was read";
  EXPECT_NE(term_index_file_name("tiny", "0123456789abcdef"), term_index_file_name("other", "0123456789abcdef"));
  EXPECT_NE(term_index_file_name("tiny", "0123456789abcdef"), term_index_file_name("tiny", "fedcba9876543210"));
}

TEST_F(TermIndexCache, KeyFollowsTheObservationsAndTheOptions) {
  const auto base = term_index_key(*scene(), true, true);
  EXPECT_EQ(term_index_key(*scene(), true, true), base);
  EXPECT_NE(term_index_key(*scene("a kitchen with an oven"), true, true), base);
  EXPECT_NE(term_index_key(*scene(), false, true), base);
  EXPECT_NE(term_index_key(*scene(), true, false), base);
}

TEST_F(TermIndexCache, DamagedFilesAreNotUsed) {
  TermIndex index;
  index.terms = {{"kitchen"}};
  index.sources = {{"a", {{0}}}};
  const std::string text = encode_term_index(index, "k");
  EXPECT_FALSE(decode_term_index(text.substr(0, text.size() - 4), "k"));  // torn before "end"
  std::string bad_id = text;
  bad_id.replace(bad_id.find("\t1\t0"), 4, "\t1\t7");  // a term id out of range
  EXPECT_FALSE(decode_term_index(bad_id, "k"));
  EXPECT_TRUE(decode_term_index(text, "k"));
}

TEST_F(TermIndexCache, MatchingFromTheCacheGivesTheSameBitsAndAStaleFileIsReplaced) {
  const auto s = scene();
  const std::vector<ViewpointId> all = {"a", "b", "c", "d"};
  const auto uncached = matcher({});
  const auto writer = matcher(dir_.path());
  for (const std::string landmark : {"kitchen", "bedroom", "long hallway", "kitchen cabinet", "stove", "piano"}) {
    SCOPED_TRACE(landmark);
    expect_same(writer.match(*s, landmark, all), uncached.match(*s, landmark, all));
  }
  ASSERT_EQ(files_in(dir_.path()).size(), 1u);

  const auto reader = matcher(dir_.path());  // a new process, as far as the cache can tell
  for (const std::string landmark : {"kitchen", "bedroom", "long hallway", "kitchen cabinet", "stove", "piano"})
    expect_same(reader.match(*s, landmark, all), uncached.match(*s, landmark, all));

  // The reader did use the file: damage its term list and a fresh matcher finds no kitchen at c.
  const auto file = files_in(dir_.path()).front();
  std::string text;
  {
    std::ifstream in(file);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto at = text.find("\nkitchen\n");
  ASSERT_NE(at, std::string::npos);
  std::string renamed = text;
  renamed.replace(at, 9, "\npiano\n\n");
  renamed.erase(at + 7, 1);
  std::ofstream(file, std::ios::trunc) << renamed;
  EXPECT_EQ(matcher(dir_.path()).match(*s, "piano", {"c"})[0].similarity, 1.0);

  // A scene whose observations changed has another key: a second file, built from the scene.
  const auto changed = scene("a bedroom with a lamp");
  expect_same(matcher(dir_.path()).match(*changed, "kitchen", all), matcher({}).match(*changed, "kitchen", all));
  EXPECT_EQ(files_in(dir_.path()).size(), 2u);
}

// A World's scene is keyed by its observation files' bytes: found in the cache, its
// observations are never parsed (the captions file is gone by then, and reading it would
// throw); other bytes make another key.
TEST_F(TermIndexCache, AWorldSceneFoundInTheCacheNeverParsesItsObservations) {
  if (const auto why = testing::demo_world_missing(); !why.empty()) GTEST_SKIP() << why;
  testing::TempDir world_dir;
  const DataRoot root = copy_of_demo_world(world_dir);
  const fs::path cache = dir_.path() / "terms";
  std::vector<PhraseMatcher::NodeMatch> expected;
  std::string first_key;
  {
    const World world(root, MapKind::kConnectivity);
    const auto s = world.scene("demo_house");
    expected = matcher(cache).match(*s, "kitchen", s->full_graph().ids());
    first_key = term_index_key(*s, true, true);
  }
  ASSERT_EQ(files_in(cache).size(), 1u);
  {
    const World world(root, MapKind::kConnectivity);
    const auto s = world.scene("demo_house");
    EXPECT_EQ(term_index_key(*s, true, true), first_key);
    fs::remove(root.captions("demo_house"));
    expect_same(matcher(cache).match(*s, "kitchen", s->full_graph().ids()), expected);
    EXPECT_THROW(s->observations(), Error);  // a parse now fails: the match above made none
  }
  std::ofstream(root.captions("demo_house")) << "{}";
  const World world(root, MapKind::kConnectivity);
  const auto s = world.scene("demo_house");
  EXPECT_NE(term_index_key(*s, true, true), first_key);
  (void)matcher(cache).match(*s, "kitchen", s->full_graph().ids());
  EXPECT_EQ(files_in(cache).size(), 2u);
}

TEST_F(TermIndexCache, AMalformedObservationFileIsNamedWhenTheObservationsAreFirstUsed) {
  if (const auto why = testing::demo_world_missing(); !why.empty()) GTEST_SKIP() << why;
  testing::TempDir world_dir;
  const DataRoot root = copy_of_demo_world(world_dir);
  std::ofstream(root.objects("demo_house")) << "{\"x\": ";
  const World world(root, MapKind::kConnectivity);
  const auto s = world.scene("demo_house");
  try {
    (void)matcher(dir_.path()).match(*s, "kitchen", s->full_graph().ids());
    FAIL() << "a malformed objects file was not reported";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(root.objects("demo_house").string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir_.path()));
}

// The blocks file is what a later matcher scores with (changing its floats changes its
// answers), a file of the wrong size is replaced, and other word vectors have other blocks.
TEST_F(TermIndexCache, TermBlocksAreMappedFromTheCacheAndADamagedFileIsReplaced) {
  const auto s = scene();
  const std::vector<ViewpointId> all = {"a", "b", "c", "d"};
  const auto uncached = matcher({});
  const std::vector<std::string> landmarks{"bedroom", "long hallway", "kitchen cabinet", "stove", "piano"};
  // One landmark against the nodes (retrieval) and several at once (grounding) both score with the blocks.
  const auto expect_same_answers = [&] {
    const auto cached = matcher(dir_.path());
    for (const auto& landmark : landmarks) expect_same(cached.match(*s, landmark, all), uncached.match(*s, landmark, all));
    const auto got = cached.match(*s, landmarks, all), want = uncached.match(*s, landmarks, all);
    ASSERT_EQ(got.size(), want.size());
    for (size_t l = 0; l < got.size(); ++l) expect_same(got[l], want[l]);
  };
  expect_same_answers();
  const auto blocks = files_in(dir_.path(), ".blocks");
  ASSERT_EQ(blocks.size(), 1u);
  expect_same_answers();

  std::string bytes;
  {
    std::ifstream in(blocks.front(), std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 64u);
  std::string scaled = bytes;  // every vector float halved: the same file shape, other answers
  uint64_t terms = 0;
  std::memcpy(&terms, bytes.data() + 8, sizeof terms);  // the header's term count
  for (size_t at = (32 + terms + 63) / 64 * 64; at + 4 <= bytes.size(); at += 4) {
    float f;
    std::memcpy(&f, scaled.data() + at, 4);
    f *= 0.5f;
    std::memcpy(scaled.data() + at, &f, 4);
  }
  std::ofstream(blocks.front(), std::ios::binary | std::ios::trunc) << scaled;
  bool one_differs = false, several_differ = false;
  const auto cached = matcher(dir_.path());
  const auto several = cached.match(*s, landmarks, all), several_wanted = uncached.match(*s, landmarks, all);
  for (size_t l = 0; l < landmarks.size(); ++l) {
    const auto got = cached.match(*s, landmarks[l], all), want = uncached.match(*s, landmarks[l], all);
    for (size_t n = 0; n < all.size(); ++n) {
      one_differs = one_differs || got[n].similarity != want[n].similarity;
      several_differ = several_differ || several[l][n].similarity != several_wanted[l][n].similarity;
    }
  }
  EXPECT_TRUE(one_differs) << "the matcher did not score one landmark with the cached blocks";
  EXPECT_TRUE(several_differ) << "the matcher did not score several landmarks with the cached blocks";

  std::ofstream(blocks.front(), std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 4);
  expect_same_answers();
  EXPECT_EQ(fs::file_size(blocks.front()), bytes.size());  // rewritten whole

  const fs::path other_vectors = dir_.path() / "other-vectors.bin";
  fs::copy_file(vectors_path_, other_vectors);
  EmbeddedTextOptions options;
  options.word_vectors = other_vectors;
  options.term_index_dir = dir_.path();
  expect_same(PhraseMatcher(options).match(*s, "stove", all), uncached.match(*s, "stove", all));
  EXPECT_EQ(files_in(dir_.path(), ".blocks").size(), 2u);
  EXPECT_EQ(files_in(dir_.path()).size(), 1u);  // the same term index
}

TEST_F(TermIndexCache, RealScanMatchesTheSameWithAndWithoutTheCache) {
  const fs::path data = testing::shared_data_root();
  if (data.empty()) GTEST_SKIP() << "no shared R2R data (set TRAVEL_DATA_ROOT or put it at ../shared/data)";
  const World world(DataRoot(data), MapKind::kConnectivity);
  const auto s = world.scene("8WUmhLawc2A");
  EmbeddedTextOptions options;
  options.word_vectors = text::default_word_vectors_path();
  if (!fs::exists(options.word_vectors)) GTEST_SKIP() << "no GloVe vectors at " << options.word_vectors << " (run setup.sh)";
  const PhraseMatcher uncached(options);
  options.term_index_dir = dir_.path();
  const PhraseMatcher writer(options);
  const PhraseMatcher reader(options);
  for (const std::string landmark : {"kitchen", "wooden table", "stairs", "glass door", "bathroom sink"}) {
    const auto expected = uncached.match(*s, landmark, s->full_graph().ids());
    expect_same(writer.match(*s, landmark, s->full_graph().ids()), expected);
    expect_same(reader.match(*s, landmark, s->full_graph().ids()), expected);
  }
}

}  // namespace
}  // namespace travel
