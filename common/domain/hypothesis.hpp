#pragma once
#include "common/domain/types.hpp"

namespace travel {

// A path hypothesis: the shortest path on the planning map from the start to a retrieved goal.
struct Hypothesis {
  ViewpointId goal;
  double goal_score = 0.0;  // the retrieval score that made it a goal
  Path path;                // start ... goal
  // Geometry (describe_geometry): the first step's heading relative to the start heading, in
  // degrees, positive = clockwise = to the right (0 for a path of one node); the goal's height
  // above the start in metres.
  double first_turn_deg = 0.0;
  double rise = 0.0;
};

}  // namespace travel
