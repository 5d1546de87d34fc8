// Storing a host cache's file: whole or not at all, also when threads store it at once.
#include "common/core/cache_file.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/core/file_bytes.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

TEST(CacheFile, ThreadsStoringTheSameFileLeaveOneWholeCopy) {
  testing::TempDir dir;
  const auto file = dir.path() / "cache" / "scan.blocks";
  const std::string bytes(1 << 20, 'b');  // large enough for the writes to overlap
  for (int round = 0; round < 5; ++round) {
    std::vector<std::thread> threads;
    std::vector<char> stored(4, 0);
    for (int t = 0; t < 4; ++t) threads.emplace_back([&, t] { stored[t] = store_cache_file(file, bytes, "test"); });
    for (auto& thread : threads) thread.join();
    for (int t = 0; t < 4; ++t) ASSERT_TRUE(stored[t]) << "thread " << t << "'s store failed, round " << round;
    ASSERT_EQ(read_file_bytes(file), bytes) << "round " << round;
    ASSERT_EQ(testing::files_in(file.parent_path()).size(), 1u) << "a temporary file was left behind";
  }
}

TEST(CacheFile, AnUnwritableDirectoryOnlyCostsTheCache) {
  testing::TempDir dir;
  const auto blocker = dir.write("not-a-dir", "x");  // a file where the directory should be
  EXPECT_FALSE(store_cache_file(blocker / "scan.graph", "bytes", "test"));
  EXPECT_FALSE(std::filesystem::exists(blocker / "scan.graph"));
  EXPECT_EQ(read_file_bytes(blocker), "x");
}

// A cached value of the read-or-build helper: a number stored as its decimal text.
struct CountingBuilds {
  int builds = 0;
  int value = 42;
  int operator()() { return ++builds, value; }
  static std::optional<int> decode(std::string_view text) {
    if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos) return std::nullopt;
    return std::stoi(std::string(text));
  }
  static std::string encode(int value) { return std::to_string(value); }
};

TEST(CacheFile, ReadOrBuildStoresOnceAndReadsAfter) {
  testing::TempDir dir;
  CountingBuilds build;
  const auto get = [&] {
    return read_or_build_cache(dir.path() / "kind", "key.n", "test", std::ref(build), CountingBuilds::decode,
                               CountingBuilds::encode);
  };
  EXPECT_EQ(get(), 42);
  EXPECT_EQ(read_file_bytes(dir.path() / "kind" / "key.n"), "42");
  build.value = 7;  // what a build would give now: the stored value is read instead
  EXPECT_EQ(get(), 42);
  EXPECT_EQ(build.builds, 1);
}

TEST(CacheFile, ReadOrBuildReplacesAFileThatDoesNotDecode) {
  testing::TempDir dir;
  const auto file = dir.write("key.n", "torn");
  CountingBuilds build;
  EXPECT_EQ(read_or_build_cache(dir.path(), "key.n", "test", std::ref(build), CountingBuilds::decode,
                                CountingBuilds::encode),
            42);
  EXPECT_EQ(build.builds, 1);
  EXPECT_EQ(read_file_bytes(file), "42");
}

TEST(CacheFile, ReadOrBuildWithoutADirectoryKeepsNothing) {
  CountingBuilds build;
  for (int i = 0; i < 2; ++i)
    EXPECT_EQ(read_or_build_cache({}, "key.n", "test", std::ref(build), CountingBuilds::decode, CountingBuilds::encode),
              42);
  EXPECT_EQ(build.builds, 2);
  EXPECT_FALSE(std::filesystem::exists("key.n")) << "stored relative to the current directory";
}

}  // namespace
}  // namespace travel
