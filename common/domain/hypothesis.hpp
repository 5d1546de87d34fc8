#pragma once
#include <string>
#include <vector>

#include "common/domain/types.hpp"

namespace travel {

// A path hypothesis: the shortest path on the planning map from the start to a retrieved goal.
struct Hypothesis {
  ViewpointId goal;
  double goal_score = 0.0;  // the retrieval score that made it a goal
  Path path;                // start ... goal
  // Geometry (describe_geometry): the first step's heading relative to the start heading, in
  // degrees, positive = clockwise = to the right (0 for a path of one node); the goal's height
  // above the start, and the path's length, in metres.
  double first_turn_deg = 0.0;
  double rise = 0.0;
  double metres = 0.0;
  // Its turns and climbs as letters in order (common/method/actions.hpp).
  std::string actions{};
};

// Step 5's outcome: a score per hypothesis and the one chosen in each repeat (an index into
// the hypotheses, -1 = stay at the start).
struct Alignment {
  std::vector<double> scores;
  std::vector<int> chosen;
};

}  // namespace travel
