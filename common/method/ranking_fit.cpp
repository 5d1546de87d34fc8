#include "common/method/ranking_fit.hpp"

#include <algorithm>
#include <cmath>

#include "common/core/error.hpp"

namespace travel {

namespace {

constexpr size_t K = kRankingTermCount;

// Row-wise softmax of `scores` over one example.
Eigen::VectorXd softmax(const Eigen::VectorXd& scores) {
  Eigen::VectorXd p = (scores.array() - scores.maxCoeff()).exp();
  return p / p.sum();
}

}  // namespace

size_t best_hypothesis(const RankingExample& example, const RankingWeights& weights) {
  const Eigen::Map<const Eigen::VectorXd> w(weights.terms.data(), K);
  const Eigen::VectorXd scores = example.terms * w;
  size_t best = 0;
  for (Eigen::Index h = 1; h < scores.size(); ++h)
    if (scores[h] > scores[static_cast<Eigen::Index>(best)]) best = static_cast<size_t>(h);
  return best;
}

RankingWeights fit_ranking(const std::vector<RankingExample>& examples, const RankingWeights& start,
                           const RankingFitOptions& options) {
  if (examples.empty()) throw Error("fit ranking: no examples");
  // Standardise every term over all hypotheses; a constant term keeps a scale of 1.
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(K), square = Eigen::VectorXd::Zero(K);
  double rows = 0;
  for (const auto& e : examples) {
    if (e.terms.cols() != static_cast<Eigen::Index>(K) || e.terms.rows() != e.ndtw.size() || e.terms.rows() == 0)
      throw Error("fit ranking: an example of " + std::to_string(e.terms.rows()) + " x " +
                  std::to_string(e.terms.cols()) + " terms and " + std::to_string(e.ndtw.size()) + " labels");
    mean += e.terms.colwise().sum().transpose();
    square += e.terms.array().square().matrix().colwise().sum().transpose();
    rows += static_cast<double>(e.terms.rows());
  }
  mean /= rows;
  Eigen::VectorXd scale = (square / rows - mean.cwiseProduct(mean)).cwiseMax(0).cwiseSqrt();
  for (size_t k = 0; k < K; ++k)
    if (scale[k] < 1e-9) scale[k] = 1.0;

  std::vector<Eigen::MatrixXd> x;  // standardised terms
  std::vector<Eigen::VectorXd> target;
  x.reserve(examples.size());
  target.reserve(examples.size());
  for (const auto& e : examples) {
    x.push_back((e.terms.rowwise() - mean.transpose()).array().rowwise() / scale.transpose().array());
    target.push_back(softmax(options.sharpness * e.ndtw));
  }

  std::vector<char> fixed(K, 0), grounded(K, 0);
  for (RankingTerm t : options.fixed) fixed[t] = 1;
  for (RankingTerm t : kGroundedTerms) grounded[t] = 1;
  // In standardised units: weight_k x scale_k.
  Eigen::VectorXd w(K);
  for (size_t k = 0; k < K; ++k) w[k] = start.terms[k] * scale[k];
  Eigen::VectorXd m = Eigen::VectorXd::Zero(K), v = Eigen::VectorXd::Zero(K);
  const double n = static_cast<double>(examples.size());
  for (int step = 1; step <= options.steps; ++step) {
    Eigen::VectorXd g = options.l2 * w;
    for (size_t i = 0; i < x.size(); ++i) g += x[i].transpose() * (softmax(x[i] * w) - target[i]) / n;
    m = 0.9 * m + 0.1 * g;
    v = 0.999 * v + 0.001 * g.cwiseProduct(g);
    const double m_hat = 1.0 / (1.0 - std::pow(0.9, step)), v_hat = 1.0 / (1.0 - std::pow(0.999, step));
    for (size_t k = 0; k < K; ++k) {
      if (fixed[k]) continue;
      w[k] -= options.learning_rate * m[k] * m_hat / (std::sqrt(v[k] * v_hat) + 1e-8);
      if (grounded[k]) w[k] = std::max(0.0, w[k]);
    }
  }
  RankingWeights out = start;
  for (size_t k = 0; k < K; ++k) out.terms[k] = fixed[k] ? start.terms[k] : w[k] / scale[k];
  return out;
}

}  // namespace travel
