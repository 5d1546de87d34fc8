// Matterport3D connectivity files (<scan>_connectivity.json): NavGraph::parse_connectivity,
// the decoder behind from_connectivity, and then what the planner asks of the graph it built.
// Bad input: travel::Error.
#include <cmath>
#include <cstdio>

#include "bench/fuzz/harness_support.hpp"
#include "common/core/error.hpp"
#include "common/env/nav_graph.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  travel::fuzz::quiet_logs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const travel::NavGraph graph = travel::NavGraph::parse_connectivity(travel::fuzz::bytes(data, size), "<fuzz>", "fuzz");
    for (int i = 0; i < graph.size(); ++i) {
      TRAVEL_FUZZ_CHECK(graph.index_of(graph.id(i)) == i);
      for (int j : graph.neighbours(i)) TRAVEL_FUZZ_CHECK(j >= 0 && j < graph.size() && j != i);
    }
    if (graph.size() > 0) {
      const int last = graph.size() - 1;
      for (const auto& tree : {graph.shortest_routes(0), graph.bfs(0)}) {
        const auto path = graph.path_to(tree, last);
        TRAVEL_FUZZ_CHECK(path.empty() == (tree.hops[last] < 0));
        TRAVEL_FUZZ_CHECK(path.empty() || static_cast<int>(path.size()) == tree.hops[last] + 1);
      }
      TRAVEL_FUZZ_CHECK(!(graph.distance(0, last) < 0));
    }
  } catch (const travel::Error&) {
  }
  return 0;
}
