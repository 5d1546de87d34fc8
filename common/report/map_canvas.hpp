#pragma once
// A bird's-eye view of a scan's navigation graph: one panel per floor shown, side by side at
// one scale (x right, y up, metres), a title above and a legend on the right. Plots draw paths
// and markers on it by viewpoint id; ids not on the graph or on a floor not shown are skipped.
#include "common/images/opencv_headers.hpp"
#include <set>
#include <string>
#include <vector>

#include "common/domain/types.hpp"
#include "common/env/nav_graph.hpp"
#include "common/report/floor_levels.hpp"

namespace travel::report {

// BGR colours shared by every plot and named in the legends.
namespace colours {
inline const cv::Scalar kEdge{205, 205, 205}, kNode{150, 150, 150}, kText{30, 30, 30};
inline const cv::Scalar kReference{60, 170, 40}, kChosen{20, 100, 235}, kHypothesis{200, 120, 170};
inline const cv::Scalar kStart{20, 20, 20}, kGoal{40, 40, 200}, kLandmark{170, 40, 150}, kRetrieved{200, 90, 0};
}  // namespace colours

// Plot text must be ASCII (OpenCV's Hershey fonts): anything else becomes '?'.
std::string ascii_only(const std::string& text);

class MapCanvas {
 public:
  // `floors`: indices into levels.heights to show (all floors when empty).
  MapCanvas(const NavGraph& graph, const FloorLevels& levels, std::set<int> floors, int panel_pixels = 520);

  // The floors a set of viewpoints touches (ids not on the graph ignored).
  static std::set<int> floors_of(const NavGraph& graph, const FloorLevels& levels, const std::vector<Path>& paths);

  void draw_title(const std::string& line1, const std::string& line2 = "");
  void draw_map();
  // A polyline over consecutive viewpoints; steps between floors get a stairs mark at each end.
  void draw_path(const Path& path, const cv::Scalar& colour, int thickness, double opacity = 1.0);
  void draw_disc(const ViewpointId& id, const cv::Scalar& colour, int radius, bool filled = true);
  void draw_square(const ViewpointId& id, const cv::Scalar& colour, int half_side);
  void draw_cross(const ViewpointId& id, const cv::Scalar& colour, int half_side);
  // A short label beside the viewpoint, `slot` shifting it down so several labels stay apart.
  void draw_label(const ViewpointId& id, const std::string& text, const cv::Scalar& colour, int slot = 0);

  // Legend lines, top to bottom: a swatch (line, disc, square, cross or none) and a text.
  enum class Swatch { kLine, kFaintLine, kDisc, kRing, kSquare, kCross, kNone };
  void add_legend(Swatch swatch, const cv::Scalar& colour, const std::string& text);

  bool shown(const ViewpointId& id) const;
  const cv::Mat& image() const { return image_; }
  // Writes a PNG; throws travel::Error naming the file where it cannot.
  void write_png(const std::string& file) const;

 private:
  cv::Point point(int node) const;
  int node_of(const ViewpointId& id) const;  // -1 when not shown

  const NavGraph& graph_;
  const FloorLevels& levels_;
  std::vector<int> floors_;     // shown, ascending
  std::vector<int> panel_of_;   // per floor index: panel, -1 when not shown
  double min_x_ = 0, max_y_ = 0, scale_ = 1;
  int panel_w_ = 0, panel_h_ = 0, legend_x_ = 0, legend_y_ = 0;
  cv::Mat image_;
};

}  // namespace travel::report
