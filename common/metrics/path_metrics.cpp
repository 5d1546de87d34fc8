#include "common/metrics/path_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "common/core/error.hpp"

namespace travel::metrics {

namespace {

std::vector<int> indices(const NavGraph& g, const Path& path) {
  std::vector<int> out;
  out.reserve(path.size());
  for (const auto& vp : path) out.push_back(g.require_index(vp));
  return out;
}

void require_nonempty(const Path& prediction, const Path& reference) {
  if (prediction.empty() || reference.empty()) throw Error("path metrics need non-empty prediction and reference");
}

}  // namespace

double dtw(const NavGraph& g, const Path& prediction, const Path& reference) {
  require_nonempty(prediction, reference);
  const auto p = indices(g, prediction);
  const auto r = indices(g, reference);
  const size_t n = p.size(), m = r.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> table((n + 1) * (m + 1), inf);
  auto at = [&](size_t i, size_t j) -> double& { return table[i * (m + 1) + j]; };
  at(0, 0) = 0.0;
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      const double best = std::min({at(i - 1, j), at(i, j - 1), at(i - 1, j - 1)});
      at(i, j) = g.distance(p[i - 1], r[j - 1]) + best;
    }
  }
  return at(n, m);
}

double ndtw(const NavGraph& g, const Path& prediction, const Path& reference, double threshold) {
  return std::exp(-dtw(g, prediction, reference) / (static_cast<double>(reference.size()) * threshold));
}

double navigation_error(const NavGraph& g, const Path& prediction, const Path& reference) {
  require_nonempty(prediction, reference);
  return g.distance(prediction.back(), reference.back());
}

double path_length(const NavGraph& g, const Path& path) {
  double total = 0.0;
  for (size_t i = 1; i < path.size(); ++i) total += g.distance(path[i - 1], path[i]);
  return total;
}

bool oracle_success(const NavGraph& g, const Path& prediction, const Path& reference, double threshold) {
  require_nonempty(prediction, reference);
  const int goal = g.require_index(reference.back());
  for (int v : indices(g, prediction))
    if (g.distance(v, goal) < threshold) return true;
  return false;
}

double cls(const NavGraph& g, const Path& prediction, const Path& reference, double threshold) {
  require_nonempty(prediction, reference);
  const auto p = indices(g, prediction);
  double coverage = 0.0;
  for (int r : indices(g, reference)) {
    double nearest = std::numeric_limits<double>::infinity();
    for (int v : p) nearest = std::min(nearest, g.distance(r, v));
    coverage += std::exp(-nearest / threshold);
  }
  coverage /= static_cast<double>(reference.size());
  const double expected = coverage * path_length(g, reference);
  const double denominator = expected + std::abs(expected - path_length(g, prediction));
  return denominator > 0.0 ? coverage * expected / denominator : 0.0;
}

PathMetrics evaluate_path(const NavGraph& g, const Path& prediction, const Path& reference, double threshold) {
  PathMetrics m;
  m.ne = navigation_error(g, prediction, reference);
  m.sr = m.ne < threshold;
  m.osr = oracle_success(g, prediction, reference, threshold);
  m.exact_goal = !prediction.empty() && !reference.empty() && prediction.back() == reference.back();
  m.tl = path_length(g, prediction);
  m.dtw = dtw(g, prediction, reference);
  m.ndtw = std::exp(-m.dtw / (static_cast<double>(reference.size()) * threshold));
  m.sdtw = m.sr ? m.ndtw : 0.0;
  m.cls = cls(g, prediction, reference, threshold);
  const double shortest = g.distance(reference.front(), reference.back());
  m.spl = m.sr ? shortest / std::max(shortest, m.tl) : 0.0;
  if (m.sr && shortest == 0.0 && m.tl == 0.0) m.spl = 1.0;
  return m;
}

}  // namespace travel::metrics
