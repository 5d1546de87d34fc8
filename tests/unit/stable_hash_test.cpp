#include "common/core/stable_hash.hpp"

#include <gtest/gtest.h>

#include <string>

namespace travel {
namespace {

TEST(StableHash, IsFnv1a) {
  EXPECT_EQ(stable_hash(""), 14695981039346656037ull);
  EXPECT_EQ(stable_hash("a"), 0xaf63dc4c8601ec8cull);
}

// Digests key what is kept on disk (model replies, term indexes): they must never change.
// Expected values computed independently (Python, FNV-1a 64 over "<length>:<bytes>" per part).
TEST(StableHash, ContentHashIsPinned) {
  EXPECT_EQ(content_hash({}), "cbf29ce48422232584222325cbf29ce4");
  EXPECT_EQ(content_hash({"observation files 1", "captions", "{\"x\": 1}"}), "2b1d45076265cd27c663059b931a075a");
}

TEST(StableHash, ContentHashSeparatesParts) {
  EXPECT_NE(content_hash({"ab", "c"}), content_hash({"a", "bc"}));
  EXPECT_NE(content_hash({"abc"}), content_hash({"abc", ""}));
  const std::string big(1 << 20, 'x');
  std::string other = big;
  other[other.size() / 2] = 'y';
  EXPECT_NE(content_hash({big}), content_hash({other}));
}

}  // namespace
}  // namespace travel
