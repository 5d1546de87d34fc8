#include "common/text/glove.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "common/core/error.hpp"
#include "tests/support/word_vectors_file.hpp"

namespace travel::text {
namespace {

using testing::write_word_vectors;

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("travel_glove_test_" + std::to_string(::getpid()) + "_" + name);
}

std::string error_of(const std::filesystem::path& path) {
  try {
    WordVectors::open(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(WordVectors, RoundTripNormalisesRowsAndFindsWords) {
  const auto path = temp_file("roundtrip.bin");
  write_word_vectors(path, {"kitchen", "bar", "stove"}, {{3, 4, 0}, {0, 0, 2}, {1, 1, 0}});
  const auto vectors = WordVectors::open(path);
  EXPECT_EQ(vectors.size(), 3u);
  EXPECT_EQ(vectors.dim(), 3);
  EXPECT_EQ(vectors.word(1), "bar");
  const float* kitchen = vectors.find("kitchen");
  ASSERT_NE(kitchen, nullptr);
  EXPECT_FLOAT_EQ(kitchen[0], 0.6f);  // (3, 4, 0) / 5
  EXPECT_FLOAT_EQ(kitchen[1], 0.8f);
  EXPECT_EQ(vectors.find("Kitchen"), nullptr);
  EXPECT_EQ(vectors.find("sofa"), nullptr);
  const float* stove = vectors.find("stove");  // (1, 1, 0) / sqrt 2
  EXPECT_FLOAT_EQ(stove[0], static_cast<float>(1 / std::sqrt(2.0)));
  EXPECT_FLOAT_EQ(stove[1], stove[0]);
  EXPECT_FLOAT_EQ(vectors.find("bar")[2], 1.0f);  // (0, 0, 2) / 2
  std::filesystem::remove(path);
}

TEST(WordVectors, MovedFromKeepsWorkingInTheTarget) {
  const auto path = temp_file("move.bin");
  write_word_vectors(path, {"door"}, {{1, 0}});
  auto a = WordVectors::open(path);
  WordVectors b = std::move(a);
  ASSERT_NE(b.find("door"), nullptr);
  EXPECT_FLOAT_EQ(b.find("door")[0], 1.0f);
  std::filesystem::remove(path);
}

// Many words, so the open-addressing table probes past collisions and wraps around.
TEST(WordVectors, EveryWordFindsItsOwnRowAndNoOther) {
  const auto path = temp_file("many.bin");
  std::vector<std::string> words{"", "a"};
  std::vector<std::vector<float>> rows{{1, 0}, {0, 1}};
  for (int i = 0; i < 5000; ++i) {
    words.push_back("w" + std::to_string(i));
    rows.push_back({static_cast<float>(i + 1), 1.0f});
  }
  write_word_vectors(path, words, rows);
  const auto vectors = WordVectors::open(path);
  for (size_t r = 0; r < words.size(); ++r) ASSERT_EQ(vectors.find(words[r]), vectors.row(r)) << words[r];
  for (const char* absent : {"w5000", "w-1", "A", "w12 ", "ww1"}) EXPECT_EQ(vectors.find(absent), nullptr) << absent;
  std::filesystem::remove(path);
}

// The real vocabulary (~400k words) where setup.sh put it: each word maps back to its row.
TEST(WordVectors, RealVocabularyFindsEveryWord) {
  if (!std::filesystem::exists(default_word_vectors_path())) GTEST_SKIP() << "no " << default_word_vectors_path();
  const auto vectors = WordVectors::open(default_word_vectors_path());
  ASSERT_GT(vectors.size(), 100000u);
  for (size_t r = 0; r < vectors.size(); ++r) ASSERT_EQ(vectors.find(vectors.word(r)), vectors.row(r)) << r;
  EXPECT_EQ(vectors.find("zzzznotaword"), nullptr);
}

TEST(WordVectors, RepeatedWordIsRejectedByTheWriter) {
  const auto path = temp_file("dup.bin");
  EXPECT_THROW(write_word_vectors(path, {"a", "a"}, {{1}, {2}}), Error);
  std::filesystem::remove(path);
}

TEST(WordVectors, MissingFileNamesItAndSaysHowToCreateIt) {
  const auto path = temp_file("missing.bin");
  const std::string message = error_of(path);
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("fetch_glove.sh"), std::string::npos) << message;
}

TEST(WordVectors, CorruptFilesAreRejected) {
  const auto bad_magic = temp_file("magic.bin");
  std::ofstream(bad_magic) << "NOTGLOVE and some more bytes to pass the header size check";
  EXPECT_NE(error_of(bad_magic).find("bad magic"), std::string::npos);

  const auto truncated = temp_file("truncated.bin");
  write_word_vectors(truncated, {"hall", "way"}, {{1, 2}, {3, 4}});
  std::filesystem::resize_file(truncated, std::filesystem::file_size(truncated) - 3);
  const std::string message = error_of(truncated);
  EXPECT_NE(message.find("truncated or corrupt"), std::string::npos) << message;
  EXPECT_NE(message.find(truncated.string()), std::string::npos) << message;

  const auto tiny = temp_file("tiny.bin");
  std::ofstream(tiny) << "TRVL";
  EXPECT_NE(error_of(tiny).find("too short"), std::string::npos);
  for (const auto& p : {bad_magic, truncated, tiny}) std::filesystem::remove(p);
}

TEST(WordVectors, DefaultPathFollowsTheCacheDirectory) {
  const char* old = std::getenv("TRAVEL_CACHE_DIR");
  const std::string saved = old ? old : "";
  ::setenv("TRAVEL_CACHE_DIR", "/some/cache", 1);
  EXPECT_EQ(default_word_vectors_path(), std::filesystem::path("/some/cache/glove-6B-100d.bin"));
  if (old) ::setenv("TRAVEL_CACHE_DIR", saved.c_str(), 1);
  else ::unsetenv("TRAVEL_CACHE_DIR");
}

}  // namespace
}  // namespace travel::text
