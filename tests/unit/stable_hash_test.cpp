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

// Keys of the graph, observation and length-prior caches. Expected values computed
// independently (Python: the parts as "<uint64 little-endian length><bytes>", zero-padded to
// 32-byte blocks, four xxHash64-style lanes, MurmurHash3 finalisers).
TEST(StableHash, FastContentHashIsPinned) {
  EXPECT_EQ(fast_content_hash({}), "2684ee2f46d8b5ecb0ff53ebfbfa1153");
  EXPECT_EQ(fast_content_hash({"observation files 2", "captions", "{\"x\": 1}"}), "1adf961d723941a9511c2834b6406327");
  std::string hundred(100, '\0');
  for (int i = 0; i < 100; ++i) hundred[i] = static_cast<char>(i);
  EXPECT_EQ(fast_content_hash({hundred}), "fbaa35f2dba142c3435bf08662825184");
}

TEST(StableHash, FastContentHashSeparatesParts) {
  EXPECT_NE(fast_content_hash({"ab", "c"}), fast_content_hash({"a", "bc"}));
  EXPECT_NE(fast_content_hash({"abc"}), fast_content_hash({"abc", ""}));
  EXPECT_NE(fast_content_hash({""}), fast_content_hash({std::string_view("\0", 1)}));
  const std::string big(1 << 20, 'x');
  for (size_t at : {size_t{0}, size_t{31}, big.size() / 2, big.size() - 1}) {
    std::string other = big;
    other[at] = 'y';
    EXPECT_NE(fast_content_hash({big}), fast_content_hash({other})) << "byte " << at;
  }
}

}  // namespace
}  // namespace travel
