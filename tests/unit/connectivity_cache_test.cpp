// Parsed connectivity kept in binary by the file's bytes.
#include "common/env/connectivity_cache.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "common/core/file_bytes.hpp"
#include "tests/support/demo_world.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

namespace fs = std::filesystem;

const fs::path kDemoConnectivity = testing::demo_root() / "mp3d" / "connectivity" / "demo_house_connectivity.json";

void expect_same_graph(const NavGraph& a, const NavGraph& b) {
  ASSERT_EQ(a.ids(), b.ids());
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position(i), b.position(i)) << a.id(i);
    EXPECT_EQ(a.neighbours(i), b.neighbours(i)) << a.id(i);
  }
}

TEST(ConnectivityCache, EncodesAndDecodesExactly) {
  if (const auto why = testing::demo_world_missing(); !why.empty()) GTEST_SKIP() << why;
  const ConnectivityGraph graph = parse_connectivity_json(read_file_bytes(kDemoConnectivity), "demo");
  ASSERT_GT(graph.edges.size(), 0u);
  const std::string bytes = encode_connectivity(graph);
  const auto back = decode_connectivity(bytes);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->ids, graph.ids);
  EXPECT_EQ(back->positions, graph.positions);
  EXPECT_EQ(back->edges, graph.edges);
  for (size_t size = 0; size < bytes.size(); ++size)
    ASSERT_FALSE(decode_connectivity(std::string_view(bytes).substr(0, size))) << "cut at " << size;
  EXPECT_FALSE(decode_connectivity(bytes + '\0')) << "a byte too many";
  std::string far_edge = bytes;
  const uint32_t beyond = static_cast<uint32_t>(graph.ids.size());
  std::memcpy(far_edge.data() + far_edge.size() - sizeof beyond, &beyond, sizeof beyond);
  EXPECT_FALSE(decode_connectivity(far_edge)) << "an edge to a viewpoint past the last";
  std::string huge = bytes;
  const uint64_t count = uint64_t{1} << 60;
  std::memcpy(huge.data() + 8, &count, sizeof count);
  EXPECT_FALSE(decode_connectivity(huge)) << "more viewpoints than the file holds";
}

TEST(ConnectivityCache, TheStoredGraphIsWhatALaterLoadUsesUntilTheFileChanges) {
  if (const auto why = testing::demo_world_missing(); !why.empty()) GTEST_SKIP() << why;
  testing::TempDir dir;
  const fs::path file = dir.path() / "demo_house_connectivity.json", cache = dir.path() / "graphs";
  fs::copy_file(kDemoConnectivity, file);
  const NavGraph parsed = NavGraph::from_connectivity(file, "demo_house");
  expect_same_graph(cached_nav_graph(file, "demo_house", cache), parsed);
  const auto stored = testing::files_in(cache);
  ASSERT_EQ(stored.size(), 1u);
  expect_same_graph(cached_nav_graph(file, "demo_house", cache), parsed);

  // Replaced by the same viewpoints without edges, the stored graph is the one loaded.
  ConnectivityGraph no_edges = parse_connectivity_json(read_file_bytes(file), "demo");
  no_edges.edges.clear();
  std::ofstream(stored[0], std::ios::binary | std::ios::trunc) << encode_connectivity(no_edges);
  const NavGraph from_cache = cached_nav_graph(file, "demo_house", cache);
  for (int i = 0; i < from_cache.size(); ++i) EXPECT_TRUE(from_cache.neighbours(i).empty());

  // A damaged file is parsed again and replaced.
  std::ofstream(stored[0], std::ios::binary | std::ios::trunc) << "TRVLGRF1 torn";
  expect_same_graph(cached_nav_graph(file, "demo_house", cache), parsed);
  EXPECT_TRUE(decode_connectivity(read_file_bytes(stored[0])));

  // Other bytes (a space more), another key.
  std::ofstream(file, std::ios::app) << ' ';
  expect_same_graph(cached_nav_graph(file, "demo_house", cache), parsed);
  EXPECT_EQ(testing::files_in(cache).size(), 2u);
}

TEST(ConnectivityCache, ABadFileIsNamedAndNothingIsStored) {
  testing::TempDir dir;
  const fs::path file = dir.path() / "broken_connectivity.json", cache = dir.path() / "graphs";
  std::ofstream(file) << "[{\"image_id\": ";
  EXPECT_NE(testing::error_of([&] { cached_nav_graph(file, "broken", cache); }).find("broken_connectivity.json"),
            std::string::npos);
  EXPECT_NE(testing::error_of([&] { cached_nav_graph(dir.path() / "missing.json", "m", cache); }).find("missing.json"),
            std::string::npos);
  EXPECT_TRUE(testing::files_in(cache).empty());
}

}  // namespace
}  // namespace travel
