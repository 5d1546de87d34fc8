#pragma once
// The stage services, in pipeline order: each is a process (travel-<name>), a broker service
// name and a services.workers key.
#include <string>
#include <vector>

#include "common/method/method_options.hpp"

namespace travel {

inline constexpr const char* kLandmarksService = "landmarks";
inline constexpr const char* kRetrievalService = "retrieval";
inline constexpr const char* kPathsService = "paths";
inline constexpr const char* kGroundingService = "grounding";
inline constexpr const char* kAlignmentService = "alignment";
inline constexpr const char* kRatingService = "rating";

inline const std::vector<std::string> kStageServices{kLandmarksService, kRetrievalService, kPathsService,
                                                     kGroundingService, kAlignmentService, kRatingService};

// The ones a run with `ranking` asks: rating (Approach II) replaces grounding and alignment.
inline std::vector<std::string> stage_services_for(Ranking ranking) {
  if (ranking == Ranking::kRating) return {kLandmarksService, kRetrievalService, kPathsService, kRatingService};
  return {kLandmarksService, kRetrievalService, kPathsService, kGroundingService, kAlignmentService};
}

}  // namespace travel
