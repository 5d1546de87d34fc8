#pragma once
// An annotated object's 2-D boxes as the pointer and its prior read them: pixels of R2R's
// 640 x 480 views; a view the file gives no box for counts as the whole view.
#include <algorithm>
#include <array>
#include <cstddef>

#include "common/env/observations.hpp"

namespace travel {

inline constexpr double kViewWidth = 640, kViewHeight = 480;

inline std::array<int, 4> box_in_view(const ObjectSighting& object, size_t i) {
  return i < object.boxes.size() ? object.boxes[i] : std::array<int, 4>{0, 0, 640, 480};
}

// The share of its view a box fills.
inline double view_share(const std::array<int, 4>& box) {
  return std::max(0.0, box[2] * static_cast<double>(box[3])) / (kViewWidth * kViewHeight);
}

}  // namespace travel
