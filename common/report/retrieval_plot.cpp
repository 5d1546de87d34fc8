#include "common/report/retrieval_plot.hpp"

#include "common/images/opencv_headers.hpp"

namespace travel::report {

MapCanvas plot_retrieval(const std::string& landmark, const std::vector<ScoredNode>& ranked, const NavGraph& graph,
                         const FloorLevels& levels, const std::string& retriever_kind) {
  Path nodes;
  for (const auto& n : ranked) nodes.push_back(n.id);
  MapCanvas canvas(graph, levels, MapCanvas::floors_of(graph, levels, {nodes}));
  canvas.draw_title("retrieval: \"" + landmark + "\"   scan " + graph.scan(),
                    "top " + std::to_string(ranked.size()) + " of " + std::to_string(graph.size()) + " nodes, " +
                        retriever_kind + " retriever");
  canvas.draw_map();
  using namespace colours;
  // Darker and larger for the better ranks; drawn worst first so the best stays on top.
  for (size_t r = ranked.size(); r-- > 0;) {
    const double fade = ranked.size() > 1 ? static_cast<double>(r) / (ranked.size() - 1) : 0.0;
    const cv::Scalar colour = kRetrieved * (1.0 - 0.5 * fade) + cv::Scalar(255, 255, 255) * (0.5 * fade);
    canvas.draw_disc(ranked[r].id, colour, static_cast<int>(11 - 4 * fade));
    canvas.draw_label(ranked[r].id, cv::format("#%zu %.3f", r + 1, ranked[r].score), kText);
  }
  canvas.add_legend(MapCanvas::Swatch::kDisc, kRetrieved, "retrieved node: #rank score");
  canvas.add_legend(MapCanvas::Swatch::kNone, kText, "");
  for (size_t r = 0; r < ranked.size() && r < 15; ++r)
    canvas.add_legend(MapCanvas::Swatch::kNone, kText, cv::format("#%zu  %.3f  ", r + 1, ranked[r].score) +
                                                       (ranked[r].id.size() > 16 ? ranked[r].id.substr(0, 13) + "..." : ranked[r].id));
  return canvas;
}

}  // namespace travel::report
