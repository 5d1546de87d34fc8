#pragma once
// The paper's Figure 3 in spirit: the top-k nodes retrieved for one landmark, ranked and
// scored on the bird's-eye view of the floors they are on.
#include <string>
#include <vector>

#include "common/env/nav_graph.hpp"
#include "common/report/floor_levels.hpp"
#include "common/report/map_canvas.hpp"
#include "common/domain/types.hpp"

namespace travel::report {

MapCanvas plot_retrieval(const std::string& landmark, const std::vector<ScoredNode>& ranked, const NavGraph& graph,
                         const FloorLevels& levels, const std::string& retriever_kind);

}  // namespace travel::report
