// The model reply cache: a round trip, and processes that open one new file at the same moment
// (the workers of a fresh host) all get it, where SQLite told some "database is locked" at once.
#include "common/model_client/reply_cache.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <vector>

#include "tests/support/temp_dir.hpp"

namespace travel::model {
namespace {

TEST(ReplyCache, StoresAndFindsAReplyByItsWholeKey) {
  testing::TempDir dir;
  ReplyCache cache(dir.path() / "replies.sqlite");
  const CacheKey key{"vlm-grounding", "m temperature=0", "prompt", "abc"};
  EXPECT_FALSE(cache.find(key));
  cache.store(key, "[\"yes\"]");
  EXPECT_EQ(cache.find(key), "[\"yes\"]");
  EXPECT_FALSE(cache.find(CacheKey{"vlm-grounding", "m temperature=0", "prompt", "abd"}));
}

TEST(ReplyCache, ProcessesOpeningANewFileTogetherAllGetIt) {
  testing::TempDir dir;
  int failed = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto file = dir.path() / ("fresh-" + std::to_string(trial) + ".sqlite");
    int start[2];
    ASSERT_EQ(::pipe(start), 0);
    std::vector<pid_t> children;
    for (int i = 0; i < 8; ++i) {
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::close(start[1]);
        char go;
        (void)!::read(start[0], &go, 1);  // all of them at once: the pipe closes
        try {
          ReplyCache cache(file);
          cache.store(CacheKey{"b", "m", std::to_string(i), ""}, "r");
          ::_exit(0);
        } catch (...) {
          ::_exit(1);
        }
      }
      children.push_back(pid);
    }
    ::close(start[0]);
    ::close(start[1]);
    for (const pid_t pid : children) {
      int status = 0;
      ::waitpid(pid, &status, 0);
      failed += !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
  }
  EXPECT_EQ(failed, 0);
}

}  // namespace
}  // namespace travel::model
