#pragma once
// Pano2Land (the paper's Algorithm 1): align the ordered landmarks (rows) with the ordered
// panoramas of a path hypothesis (columns). A node matches a landmark where A[i][j] = 1; the
// alignment is monotone — once the path has reached landmark i it may stay on it or move on
// to later landmarks, never go back. dp[i][j] is the largest number of the first j nodes that
// can be matched to the first i landmarks that way:
//   dp[i][j] = max(dp[i-1][j-1], dp[i][j-1]) + 1   if A[i][j] = 1
//   dp[i][j] = max(dp[i-1][j],   dp[i][j-1])       otherwise
// and the hypothesis scores dp[R][C] / C, the share of its nodes that follow the instruction.
//
// Worked examples (the paper's Figure 2 scores; tests/unit/pano2land_test.cpp):
//   3 landmarks, 8 nodes, nodes 2-3 see landmark 1, nodes 5-6 landmark 2, node 8 landmark 3:
//   5 nodes aligned -> 5/8.
#include <vector>

#include "common/domain/types.hpp"

namespace travel {

// The full dp table, (R+1) x (C+1), row-major; dp[0][*] = dp[*][0] = 0. Cells are real-valued
// so graded matrices (scores in [0, 1]) align the same way: a match adds its score.
std::vector<std::vector<double>> pano2land_table(const GroundingMatrix& a);

// dp[R][C] / C; 0 for an empty hypothesis.
double pano2land_score(const GroundingMatrix& a);

}  // namespace travel
