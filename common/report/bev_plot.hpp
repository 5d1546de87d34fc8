#pragma once
// The paper's Figure 1 for one episode: a bird's-eye view of the floors it touches with the
// ground-truth path, the chosen path, the other kept hypotheses fainter, start and goal, and
// the nodes of the chosen path where each landmark was grounded best.
#include "common/env/nav_graph.hpp"
#include "common/report/episode_record.hpp"
#include "common/report/floor_levels.hpp"
#include "common/report/map_canvas.hpp"

namespace travel::report {

// `graph`: the scan's full navigation graph (every viewpoint a path may visit has a position).
MapCanvas plot_episode(const EpisodeRecord& episode, const NavGraph& graph, const FloorLevels& levels);

// Per landmark, the chosen path's nodes where its grounding is highest (ties all, none when
// it is 0 everywhere); empty when no hypothesis was chosen.
std::vector<std::vector<ViewpointId>> grounded_nodes(const EpisodeRecord& episode);

}  // namespace travel::report
