#include "common/method/pano2land.hpp"

#include <algorithm>

#include "common/core/error.hpp"

namespace travel {

std::vector<std::vector<double>> pano2land_table(const GroundingMatrix& a) {
  const size_t rows = a.size();
  const size_t cols = rows ? a[0].size() : 0;
  // Checked before the table is allocated: a request's matrix of many empty rows after one long
  // row would otherwise ask for rows x cols cells.
  for (const auto& row : a)
    if (row.size() != cols) throw Error("pano2land: grounding matrix rows differ in length");
  std::vector<std::vector<double>> dp(rows + 1, std::vector<double>(cols + 1, 0.0));
  for (size_t i = 1; i <= rows; ++i) {
    for (size_t j = 1; j <= cols; ++j) {
      // With a binary A a match always beats skipping, so this is exactly Algorithm 1; the
      // three-way max keeps graded scores sound too.
      const double skip = std::max(dp[i - 1][j], dp[i][j - 1]);
      const double match = a[i - 1][j - 1];
      dp[i][j] = match > 0.0 ? std::max(skip, std::max(dp[i - 1][j - 1], dp[i][j - 1]) + match) : skip;
    }
  }
  return dp;
}

double pano2land_score(const GroundingMatrix& a) {
  if (a.empty() || a[0].empty()) return 0.0;
  const auto dp = pano2land_table(a);
  return dp.back().back() / static_cast<double>(a[0].size());
}

}  // namespace travel
