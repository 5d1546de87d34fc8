#include "common/report/bev_plot.hpp"

#include <algorithm>
#include <map>
#include "common/images/opencv_headers.hpp"

namespace travel::report {

std::vector<std::vector<ViewpointId>> grounded_nodes(const EpisodeRecord& e) {
  std::vector<std::vector<ViewpointId>> nodes(e.landmarks.size());
  const auto* matrix = e.chosen_grounding();
  if (!matrix || e.chosen >= static_cast<int>(e.hypotheses.size())) return nodes;
  const Path& path = e.hypotheses[e.chosen];
  for (size_t l = 0; l < matrix->size() && l < nodes.size(); ++l) {
    const auto& row = (*matrix)[l];
    const size_t n = std::min(row.size(), path.size());
    if (n == 0) continue;
    const double best = *std::max_element(row.begin(), row.begin() + static_cast<long>(n));
    if (best <= 0) continue;
    for (size_t k = 0; k < n; ++k)
      if (row[k] == best && std::find(nodes[l].begin(), nodes[l].end(), path[k]) == nodes[l].end())
        nodes[l].push_back(path[k]);
  }
  return nodes;
}

MapCanvas plot_episode(const EpisodeRecord& e, const NavGraph& graph, const FloorLevels& levels) {
  std::vector<Path> touched = e.hypotheses;
  touched.push_back(e.reference);
  touched.push_back(e.chosen_path);
  MapCanvas canvas(graph, levels, MapCanvas::floors_of(graph, levels, touched));
  using namespace colours;
  using Swatch = MapCanvas::Swatch;

  std::string metrics;
  if (!e.ok()) {
    metrics = "error: " + e.error;
  } else {
    metrics = cv::format("nDTW %.3f   SR %.0f", e.ndtw.value_or(0), e.sr.value_or(0));
    if (e.spl) metrics += cv::format("   SPL %.3f", *e.spl);
    if (e.ne) metrics += cv::format("   NE %.2f m", *e.ne);
  }
  canvas.draw_title("episode " + e.id + "   scan " + e.scan, metrics);
  canvas.draw_map();

  for (size_t h = 0; h < e.hypotheses.size(); ++h)
    if (static_cast<int>(h) != e.chosen) canvas.draw_path(e.hypotheses[h], kHypothesis, 3, 0.45);
  canvas.draw_path(e.reference, kReference, 9);
  canvas.draw_path(e.chosen_path, kChosen, 3);

  const auto grounded = grounded_nodes(e);
  std::map<ViewpointId, std::string> labels;
  for (size_t l = 0; l < grounded.size(); ++l)
    for (const auto& id : grounded[l]) {
      auto& label = labels[id];
      label += (label.empty() ? "L" : ",L") + std::to_string(l + 1);
    }
  for (const auto& [id, label] : labels) {
    canvas.draw_disc(id, kLandmark, 8, false);
    canvas.draw_label(id, label, kLandmark);
  }
  if (!e.reference.empty()) {
    canvas.draw_square(e.reference.front(), kStart, 6);
    canvas.draw_disc(e.reference.back(), kGoal, 11, false);
    canvas.draw_disc(e.reference.back(), kGoal, 4);
  }
  if (!e.chosen_path.empty()) canvas.draw_cross(e.chosen_path.back(), kChosen, 7);

  canvas.add_legend(Swatch::kLine, kReference, "ground truth");
  canvas.add_legend(Swatch::kLine, kChosen, "chosen path (first repeat)");
  if (e.hypotheses.size() > 1) canvas.add_legend(Swatch::kFaintLine, kHypothesis, "other kept hypotheses");
  canvas.add_legend(Swatch::kSquare, kStart, "start");
  canvas.add_legend(Swatch::kRing, kGoal, "goal (end of ground truth)");
  canvas.add_legend(Swatch::kCross, kChosen, "stop (end of chosen path)");
  canvas.add_legend(Swatch::kRing, kLandmark, "landmark Ln grounded best here");
  canvas.add_legend(Swatch::kNone, kText, "");
  canvas.add_legend(Swatch::kNone, kText, e.landmarks.empty() ? "no landmarks extracted" : "landmarks:");
  for (size_t l = 0; l < e.landmarks.size(); ++l) {
    const bool placed = l < grounded.size() && !grounded[l].empty();
    canvas.add_legend(Swatch::kNone, kText,
                      "L" + std::to_string(l + 1) + "  " + e.landmarks[l] + (placed ? "" : "  (not grounded)"));
  }
  if (!e.note.empty()) {
    canvas.add_legend(Swatch::kNone, kText, "");
    canvas.add_legend(Swatch::kNone, kText, "note: " + e.note);
  }
  return canvas;
}

}  // namespace travel::report
