#include "common/text/lemmatizer.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace travel::text {
namespace {

TEST(Lemmatizer, PluralNounsBecomeSingular) {
  auto& l = Lemmatizer::instance();
  EXPECT_EQ(l.noun_lemma("hallways"), "hallway");
  EXPECT_EQ(l.noun_lemma("shelves"), "shelf");
  EXPECT_EQ(l.noun_lemma("stairs"), "stair");
  EXPECT_EQ(l.noun_lemma("bathroom"), "bathroom");
  EXPECT_EQ(l.noun_lemma("wooden"), "wooden");  // no noun sense: unchanged
}

TEST(Lemmatizer, PartsOfSpeech) {
  auto& l = Lemmatizer::instance();
  const auto kitchen = l.senses("kitchen");
  EXPECT_TRUE(kitchen.noun);
  EXPECT_FALSE(kitchen.verb);
  const auto walking = l.senses("walking");
  EXPECT_TRUE(walking.verb);
  EXPECT_EQ(walking.verb_lemma, "walk");
  EXPECT_TRUE(l.senses("wooden").adjective);
  EXPECT_FALSE(l.senses("wooden").noun);
  EXPECT_FALSE(l.senses("xyzzyq").known());
}

TEST(Lemmatizer, ConcurrentLookUpsAgree) {
  auto& l = Lemmatizer::instance();
  const std::vector<std::string> words = {"sofas", "chairs", "doorways", "tables", "bedrooms", "couches"};
  std::vector<std::thread> threads;
  std::vector<std::vector<std::string>> results(4);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 50; ++round)
        for (const auto& w : words) results[t].push_back(l.noun_lemma(w));
    });
  for (auto& th : threads) th.join();
  for (const auto& r : results) EXPECT_EQ(r, results[0]);
  EXPECT_EQ(results[0][0], "sofa");
  EXPECT_EQ(results[0][5], "couch");
}

}  // namespace
}  // namespace travel::text
