// The Lemmatizer's answers kept on disk for the next process.
#include "common/text/lemma_answers.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "common/core/file_bytes.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel::text {
namespace {

namespace fs = std::filesystem;

void expect_same(const WordSenses& a, const WordSenses& b, const std::string& word) {
  EXPECT_EQ(a.noun, b.noun) << word;
  EXPECT_EQ(a.verb, b.verb) << word;
  EXPECT_EQ(a.adjective, b.adjective) << word;
  EXPECT_EQ(a.adverb, b.adverb) << word;
  EXPECT_EQ(a.noun_lemma, b.noun_lemma) << word;
  EXPECT_EQ(a.verb_lemma, b.verb_lemma) << word;
}

const std::vector<std::string> kWords = {"stairs", "walking", "left", "kitchen", "wooden", "quickly", "xyzzyq"};

TEST(LemmaAnswers, WrittenAnswersReadBackAndOddFieldsAreLeftOut) {
  testing::TempDir dir;
  LemmaAnswers answers;
  answers.senses["walking"] = {false, true, true, false, "walking", "walk"};
  answers.senses["bad\tword"] = {true, false, false, false, "x", "x"};
  answers.noun_lemmas["shelves"] = "shelf";
  const auto file = lemma_answers_file(dir.path(), "k1");
  write_lemma_answers(file, "k1", answers);
  LemmaAnswers back;
  ASSERT_TRUE(read_lemma_answers(file, "k1", back));
  ASSERT_EQ(back.senses.size(), 1u);
  expect_same(back.senses.at("walking"), answers.senses.at("walking"), "walking");
  EXPECT_EQ(back.noun_lemmas.at("shelves"), "shelf");
  LemmaAnswers other;
  EXPECT_FALSE(read_lemma_answers(file, "k2", other)) << "another dictionary's answers were read";
  EXPECT_FALSE(read_lemma_answers(dir.path() / "missing.lemmas", "k1", other));

  const std::string text = read_file_bytes(file);
  std::ofstream(file, std::ios::trunc) << text.substr(0, text.size() - 1);  // torn
  EXPECT_FALSE(read_lemma_answers(file, "k1", other));
  std::ofstream(file, std::ios::trunc) << text << "s\twalked\t11\twalked\twalk\n";  // three flags short
  EXPECT_FALSE(read_lemma_answers(file, "k1", other));
  EXPECT_EQ(other.size(), 0u) << "a damaged file added answers";
}

TEST(LemmaAnswers, ALaterLemmatizerAnswersFromTheFile) {
  testing::TempDir dir;
  Lemmatizer wordnet({});  // asks WordNet itself, keeps nothing
  {
    Lemmatizer first(dir.path());
    for (const auto& w : kWords) expect_same(first.senses(w), wordnet.senses(w), w);
    EXPECT_EQ(first.noun_lemma("shelves"), "shelf");
  }  // saved here
  const auto files = testing::files_in(dir.path());
  ASSERT_EQ(files.size(), 1u);
  {
    Lemmatizer second(dir.path());
    for (const auto& w : kWords) expect_same(second.senses(w), wordnet.senses(w), w);
  }
  // The stored answers are what a later one uses: changed in the file, they come back changed.
  std::string text = read_file_bytes(files[0]);
  const auto at = text.find("\tstair\t");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 7, "\tstaircase\t");
  std::ofstream(files[0], std::ios::trunc) << text;
  Lemmatizer third(dir.path());
  EXPECT_EQ(third.senses("stairs").noun_lemma, "staircase");
}

TEST(LemmaAnswers, SavesKeepWhatOtherProcessesStored) {
  testing::TempDir dir;
  Lemmatizer a(dir.path()), b(dir.path());
  a.senses("chairs");
  b.senses("tables");
  a.save_answers();
  b.save_answers();  // reads a's answers before writing
  ASSERT_EQ(testing::files_in(dir.path()).size(), 1u);
  const std::string text = read_file_bytes(testing::files_in(dir.path())[0]);
  EXPECT_NE(text.find("s\tchairs\t"), std::string::npos);
  EXPECT_NE(text.find("s\ttables\t"), std::string::npos);
}

}  // namespace
}  // namespace travel::text
