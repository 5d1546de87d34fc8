// The length prior's text form and its cache by training-file content.
#include "common/method/length_prior_cache.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "common/core/error.hpp"
#include "common/env/r2r_episodes.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

namespace fs = std::filesystem;

// An R2R file of one path per (instruction, hops) pair.
std::string r2r_json(const std::vector<std::pair<std::string, int>>& paths) {
  std::string json = "[";
  for (size_t i = 0; i < paths.size(); ++i) {
    json += (i ? "," : "") + std::string("{\"scan\": \"s\", \"path_id\": ") + std::to_string(i) + ", \"path\": [\"v0\"";
    for (int h = 1; h <= paths[i].second; ++h) json += ", \"v" + std::to_string(h) + "\"";
    json += "], \"instructions\": [\"" + paths[i].first + "\"]}";
  }
  return json + "]";
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file, std::ios::trunc) << text; }

// Every probability the ranking can ask for agrees.
void expect_same_prior(const LengthPrior& a, const LengthPrior& b) {
  for (int words = 0; words < 80; ++words)
    for (int hops = -1; hops < 12; ++hops)
      ASSERT_EQ(a.probability(words, hops), b.probability(words, hops)) << words << " words, " << hops << " hops";
}

const std::vector<std::pair<std::string, int>> kPaths = {
    {"Walk to the door.", 2}, {"Walk to the door.", 2}, {"Walk to the door.", 4},
    {"Walk past the long table and the chairs, then wait by the window at the end of the hall.", 6}};

TEST(LengthPriorText, ParsesBackExactly) {
  testing::TempDir dir;
  write(dir.path() / "train.json", r2r_json(kPaths));
  const LengthPrior prior = LengthPrior::fit(load_r2r_episodes(dir.path() / "train.json"));
  const auto back = LengthPrior::parse(prior.serialize());
  ASSERT_TRUE(back);
  expect_same_prior(prior, *back);
  const std::string text = prior.serialize();
  EXPECT_FALSE(LengthPrior::parse(text.substr(0, text.size() - 1))) << "torn before the last line's end";
  EXPECT_FALSE(LengthPrior::parse("length-prior 8 9\n" + text.substr(text.find('\n') + 1))) << "other bins";
  std::string negative = text;
  negative.replace(negative.find(" 2"), 2, " -2");
  EXPECT_FALSE(LengthPrior::parse(negative));
  EXPECT_FALSE(LengthPrior::parse(text + "0\n")) << "a bin too many";
}

TEST(LengthPriorCache, FitsOnceThenReadsTheCacheUntilTheFileChanges) {
  testing::TempDir dir;
  const fs::path train = dir.path() / "train.json", cache = dir.path() / "cache";
  write(train, r2r_json(kPaths));
  const LengthPrior fitted = LengthPrior::fit(load_r2r_episodes(train));
  expect_same_prior(fitted_length_prior(train, cache), fitted);
  const auto files = testing::files_in(cache);
  ASSERT_EQ(files.size(), 1u);

  // The stored counts are what a later call uses: replaced by another prior's, they come back.
  const LengthPrior other = LengthPrior::fit(parse_r2r_episodes(r2r_json({{"Go.", 1}}), "other"));
  write(files[0], other.serialize());
  expect_same_prior(fitted_length_prior(train, cache), other);

  // A damaged file is fitted again and replaced.
  write(files[0], "length-prior 8 8\n1 x\n");
  expect_same_prior(fitted_length_prior(train, cache), fitted);
  ASSERT_TRUE(LengthPrior::parse([&] {
    std::ifstream in(files[0]);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }()));

  // Other bytes, another key: fitted from the new file.
  auto changed = kPaths;
  changed.push_back({"Walk to the door.", 3});
  write(train, r2r_json(changed));
  expect_same_prior(fitted_length_prior(train, cache), LengthPrior::fit(load_r2r_episodes(train)));
  EXPECT_EQ(testing::files_in(cache).size(), 2u);
}

TEST(LengthPriorCache, ABadTrainingFileIsNamed) {
  testing::TempDir dir;
  write(dir.path() / "train.json", "{\"not\": \"a list\"}");
  EXPECT_NE(testing::error_of([&] { fitted_length_prior(dir.path() / "train.json", dir.path() / "cache"); }).find("train.json"),
            std::string::npos);
  EXPECT_NE(testing::error_of([&] { fitted_length_prior(dir.path() / "missing.json", dir.path() / "cache"); }).find("missing.json"),
            std::string::npos);
  EXPECT_TRUE(testing::files_in(dir.path() / "cache").empty());
}

}  // namespace
}  // namespace travel
