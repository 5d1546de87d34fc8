#include "common/report/map_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/core/error.hpp"
#include "common/images/image_files.hpp"

namespace travel::report {

namespace {

constexpr int kTitleHeight = 58, kPad = 40, kPanelLabel = 22, kLegendWidth = 360, kLegendLine = 20, kMinHeight = 440;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

void put_text(cv::Mat& image, const std::string& text, cv::Point at, double size, const cv::Scalar& colour,
              int thickness = 1) {
  cv::putText(image, ascii_only(text), at, kFont, size, colour, thickness, cv::LINE_AA);
}

}  // namespace

std::string ascii_only(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += (c < 0x20) ? ' ' : static_cast<char>(c);
    } else if ((c & 0xC0) != 0x80) {
      out += '?';  // the lead byte of a UTF-8 sequence; its continuation bytes are dropped
    }
  }
  return out;
}

std::set<int> MapCanvas::floors_of(const NavGraph& graph, const FloorLevels& levels, const std::vector<Path>& paths) {
  std::set<int> floors;
  for (const auto& path : paths)
    for (const auto& id : path)
      if (const int i = graph.index_of(id); i >= 0) floors.insert(levels.floor_of[i]);
  return floors;
}

MapCanvas::MapCanvas(const NavGraph& graph, const FloorLevels& levels, std::set<int> floors, int panel_pixels)
    : graph_(graph), levels_(levels) {
  if (floors.empty())
    for (int f = 0; f < static_cast<int>(levels.heights.size()); ++f) floors.insert(f);
  floors_.assign(floors.begin(), floors.end());
  panel_of_.assign(levels.heights.size(), -1);
  for (size_t p = 0; p < floors_.size(); ++p) panel_of_[floors_[p]] = static_cast<int>(p);
  // One scale for every panel: the bounding box of all nodes on the floors shown.
  double min_x = std::numeric_limits<double>::max(), max_x = -min_x, min_y = min_x, max_y = -min_x;
  for (int i = 0; i < graph.size(); ++i) {
    if (panel_of_[levels.floor_of[i]] < 0) continue;
    const auto& p = graph.position(i);
    min_x = std::min(min_x, p.x()), max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y()), max_y = std::max(max_y, p.y());
  }
  if (min_x > max_x) min_x = max_x = min_y = max_y = 0;
  const double extent = std::max({max_x - min_x, max_y - min_y, 1.0});
  scale_ = panel_pixels / extent;
  min_x_ = min_x, max_y_ = max_y;
  panel_w_ = static_cast<int>(std::ceil((max_x - min_x) * scale_)) + 2 * kPad;
  panel_h_ = static_cast<int>(std::ceil((max_y - min_y) * scale_)) + 2 * kPad + kPanelLabel;
  panel_w_ = std::max(panel_w_, 220);
  const int width = static_cast<int>(floors_.size()) * panel_w_ + kLegendWidth;
  const int height = std::max(kTitleHeight + panel_h_, kMinHeight);
  image_ = cv::Mat(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  legend_x_ = static_cast<int>(floors_.size()) * panel_w_ + 16;
  legend_y_ = kTitleHeight + 10;
  for (size_t p = 0; p < floors_.size(); ++p) {
    const int x0 = static_cast<int>(p) * panel_w_;
    cv::rectangle(image_, {x0 + 4, kTitleHeight}, {x0 + panel_w_ - 4, kTitleHeight + panel_h_ - 4},
                  cv::Scalar(235, 235, 235), 1);
    const std::string label = floors_.size() == 1 && levels.heights.size() == 1
                                  ? "one floor"
                                  : "floor " + std::to_string(floors_[p] + 1) + " of " +
                                        std::to_string(levels.heights.size()) + " (camera z " +
                                        cv::format("%.1f", levels.heights[floors_[p]]) + " m)";
    put_text(image_, label, {x0 + 10, kTitleHeight + 17}, 0.45, colours::kText);
  }
  // A scale bar of one metre-ish round length in the first panel.
  const double metres = extent > 20 ? 5 : (extent > 6 ? 2 : 1);
  const int bar = static_cast<int>(metres * scale_);
  const cv::Point b0{kPad, kTitleHeight + panel_h_ - 12};
  cv::line(image_, b0, b0 + cv::Point(bar, 0), colours::kText, 2);
  put_text(image_, cv::format("%.0f m", metres), b0 + cv::Point(bar + 6, 4), 0.4, colours::kText);
}

int MapCanvas::node_of(const ViewpointId& id) const {
  const int i = graph_.index_of(id);
  return i >= 0 && panel_of_[levels_.floor_of[i]] >= 0 ? i : -1;
}

bool MapCanvas::shown(const ViewpointId& id) const { return node_of(id) >= 0; }

cv::Point MapCanvas::point(int node) const {
  const auto& p = graph_.position(node);
  const int panel = panel_of_[levels_.floor_of[node]];
  return {panel * panel_w_ + kPad + static_cast<int>(std::lround((p.x() - min_x_) * scale_)),
          kTitleHeight + kPanelLabel + kPad + static_cast<int>(std::lround((max_y_ - p.y()) * scale_))};
}

void MapCanvas::draw_title(const std::string& line1, const std::string& line2) {
  put_text(image_, line1, {12, 24}, 0.65, colours::kText, 2);
  if (!line2.empty()) put_text(image_, line2, {12, 47}, 0.5, colours::kText);
}

void MapCanvas::draw_map() {
  for (int i = 0; i < graph_.size(); ++i) {
    if (node_of(graph_.id(i)) < 0) continue;
    for (const int j : graph_.neighbours(i))
      if (j > i && node_of(graph_.id(j)) >= 0 && levels_.floor_of[i] == levels_.floor_of[j])
        cv::line(image_, point(i), point(j), colours::kEdge, 1, cv::LINE_AA);
  }
  for (int i = 0; i < graph_.size(); ++i)
    if (node_of(graph_.id(i)) >= 0) cv::circle(image_, point(i), 3, colours::kNode, cv::FILLED, cv::LINE_AA);
}

void MapCanvas::draw_path(const Path& path, const cv::Scalar& colour, int thickness, double opacity) {
  cv::Mat layer = opacity < 1.0 ? image_.clone() : image_;
  auto stairs_mark = [&](int node, bool up) {
    const cv::Point c = point(node);
    const int s = 7;
    std::vector<cv::Point> triangle = up ? std::vector<cv::Point>{c + cv::Point(0, -s - 6), c + cv::Point(-s, -6), c + cv::Point(s, -6)}
                                         : std::vector<cv::Point>{c + cv::Point(0, s + 6), c + cv::Point(-s, 6), c + cv::Point(s, 6)};
    cv::fillConvexPoly(layer, triangle, colour, cv::LINE_AA);
  };
  int previous = -1;
  for (const auto& id : path) {
    const int node = node_of(id);
    if (node >= 0 && previous >= 0) {
      if (levels_.floor_of[node] == levels_.floor_of[previous]) {
        cv::line(layer, point(previous), point(node), colour, thickness, cv::LINE_AA);
      } else {
        const bool up = levels_.heights[levels_.floor_of[node]] > levels_.heights[levels_.floor_of[previous]];
        stairs_mark(previous, up);
        stairs_mark(node, !up);
      }
    }
    previous = node;
  }
  if (opacity < 1.0) cv::addWeighted(layer, opacity, image_, 1.0 - opacity, 0, image_);
}

void MapCanvas::draw_disc(const ViewpointId& id, const cv::Scalar& colour, int radius, bool filled) {
  if (const int n = node_of(id); n >= 0) cv::circle(image_, point(n), radius, colour, filled ? cv::FILLED : 2, cv::LINE_AA);
}

void MapCanvas::draw_square(const ViewpointId& id, const cv::Scalar& colour, int h) {
  if (const int n = node_of(id); n >= 0) cv::rectangle(image_, point(n) - cv::Point(h, h), point(n) + cv::Point(h, h), colour, cv::FILLED);
}

void MapCanvas::draw_cross(const ViewpointId& id, const cv::Scalar& colour, int h) {
  if (const int n = node_of(id); n >= 0) {
    const cv::Point c = point(n);
    cv::line(image_, c - cv::Point(h, h), c + cv::Point(h, h), colour, 3, cv::LINE_AA);
    cv::line(image_, c + cv::Point(-h, h), c + cv::Point(h, -h), colour, 3, cv::LINE_AA);
  }
}

void MapCanvas::draw_label(const ViewpointId& id, const std::string& text, const cv::Scalar& colour, int slot) {
  if (const int n = node_of(id); n >= 0) {
    const cv::Point node = point(n);
    const int width = cv::getTextSize(ascii_only(text), kFont, 0.45, 1, nullptr).width;
    const int panel_right = (panel_of_[levels_.floor_of[n]] + 1) * panel_w_ - 6;
    // Right of the node, or left of it where the label would leave its panel.
    const int x = node.x + 9 + width <= panel_right ? node.x + 9 : node.x - 9 - width;
    const cv::Point at{x, node.y - 6 + 15 * slot};
    put_text(image_, text, at, 0.45, cv::Scalar(255, 255, 255), 4);  // a halo keeps it readable over lines
    put_text(image_, text, at, 0.45, colour, 1);
  }
}

void MapCanvas::add_legend(Swatch swatch, const cv::Scalar& colour, const std::string& text) {
  if (legend_y_ + kLegendLine + 8 > image_.rows)
    cv::copyMakeBorder(image_, image_, 0, kLegendLine * 4, 0, 0, cv::BORDER_CONSTANT, cv::Scalar(255, 255, 255));
  const cv::Point c{legend_x_ + 14, legend_y_ + 6};
  switch (swatch) {
    case Swatch::kLine: cv::line(image_, c - cv::Point(12, 0), c + cv::Point(12, 0), colour, 4, cv::LINE_AA); break;
    case Swatch::kFaintLine: {
      cv::Mat layer = image_.clone();
      cv::line(layer, c - cv::Point(12, 0), c + cv::Point(12, 0), colour, 3, cv::LINE_AA);
      cv::addWeighted(layer, 0.45, image_, 0.55, 0, image_);
      break;
    }
    case Swatch::kDisc: cv::circle(image_, c, 6, colour, cv::FILLED, cv::LINE_AA); break;
    case Swatch::kRing: cv::circle(image_, c, 7, colour, 2, cv::LINE_AA); break;
    case Swatch::kSquare: cv::rectangle(image_, c - cv::Point(6, 6), c + cv::Point(6, 6), colour, cv::FILLED); break;
    case Swatch::kCross:
      cv::line(image_, c - cv::Point(6, 6), c + cv::Point(6, 6), colour, 3, cv::LINE_AA);
      cv::line(image_, c + cv::Point(-6, 6), c + cv::Point(6, -6), colour, 3, cv::LINE_AA);
      break;
    case Swatch::kNone: break;
  }
  std::string line = ascii_only(text);
  if (line.size() > 38) line = line.substr(0, 35) + "...";
  put_text(image_, line, {legend_x_ + (swatch == Swatch::kNone ? 4 : 34), legend_y_ + 11}, 0.45, colours::kText);
  legend_y_ += kLegendLine;
}

void MapCanvas::write_png(const std::string& file) const { images::write_png(file, image_); }

}  // namespace travel::report
