// Storing a host cache's file: whole or not at all, also when threads store it at once.
#include "common/core/cache_file.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace travel
