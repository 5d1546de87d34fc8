#include "common/method/ranking_fit.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "common/core/error.hpp"

namespace travel {

namespace {

constexpr size_t K = kRankingTermCount;

// Row-wise softmax of `scores` over one example.
Eigen::VectorXd softmax(const Eigen::VectorXd& scores) {
  Eigen::VectorXd p = (scores.array() - scores.maxCoeff()).exp();
  return p / p.sum();
}

// The examples' terms standardised over all hypotheses (a constant term keeps a scale of 1),
// and each example's target: the softmax of sharpness x its qualities.
struct Standardised {
  Eigen::VectorXd mean, scale;
  std::vector<Eigen::MatrixXd> x;
  std::vector<Eigen::VectorXd> target;

  Standardised(const std::vector<RankingExample>& examples, double sharpness, size_t columns = K) {
    if (examples.empty()) throw Error("fit ranking: no examples");
    mean = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(columns));
    Eigen::VectorXd square = mean;
    double rows = 0;
    for (const auto& e : examples) {
      if (e.terms.cols() != static_cast<Eigen::Index>(columns) || e.terms.rows() != e.ndtw.size() || e.terms.rows() == 0)
        throw Error("fit ranking: an example of " + std::to_string(e.terms.rows()) + " x " +
                    std::to_string(e.terms.cols()) + " terms and " + std::to_string(e.ndtw.size()) + " labels");
      mean += e.terms.colwise().sum().transpose();
      square += e.terms.array().square().matrix().colwise().sum().transpose();
      rows += static_cast<double>(e.terms.rows());
    }
    mean /= rows;
    scale = (square / rows - mean.cwiseProduct(mean)).cwiseMax(0).cwiseSqrt();
    for (Eigen::Index k = 0; k < scale.size(); ++k)
      if (scale[k] < 1e-9) scale[k] = 1.0;
    x.reserve(examples.size());
    target.reserve(examples.size());
    for (const auto& e : examples) {
      x.push_back((e.terms.rowwise() - mean.transpose()).array().rowwise() / scale.transpose().array());
      target.push_back(softmax(sharpness * e.ndtw));
    }
  }
};

// One Adam step on `w` for gradient `g`, with its moments m and v.
template <typename T>
void adam_step(T& w, const T& g, T& m, T& v, int step, double learning_rate) {
  m = 0.9 * m + 0.1 * g;
  v = 0.999 * v + 0.001 * g.cwiseProduct(g);
  const double m_hat = 1.0 / (1.0 - std::pow(0.9, step)), v_hat = 1.0 / (1.0 - std::pow(0.999, step));
  w.array() -= learning_rate * m.array() * m_hat / ((v.array() * v_hat).sqrt() + 1e-8);
}

std::vector<double> as_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

RerankInputs row_inputs(const Eigen::MatrixXd& inputs, Eigen::Index row) {
  RerankInputs in{};
  for (size_t k = 0; k < kRerankInputs; ++k) in[k] = inputs(row, static_cast<Eigen::Index>(k));
  return in;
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
  const Standardised data(examples, options.sharpness);
  const auto& [mean, scale, x, target] = data;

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

std::vector<RankingExample> best_of(const std::vector<RankingExample>& examples, const RankingWeights& weights,
                                    int top) {
  const Eigen::Map<const Eigen::VectorXd> w(weights.terms.data(), K);
  std::vector<RankingExample> out;
  out.reserve(examples.size());
  for (const auto& e : examples) {
    if (e.steps_and_metres.rows() != e.terms.rows())
      throw Error("fit reranker: an example without each hypothesis's steps and metres");
    const Eigen::VectorXd scores = e.terms * w;
    const std::vector<size_t> best =
        best_scoring({scores.data(), scores.data() + scores.size()}, static_cast<size_t>(std::max(top, 1)));
    RankingExample narrowed{e.scan, Eigen::MatrixXd(best.size(), kRerankInputs), Eigen::VectorXd(best.size()), {},
                            e.words};
    for (size_t i = 0; i < best.size(); ++i) {
      const auto h = static_cast<Eigen::Index>(best[i]);
      const RerankInputs in =
          rerank_inputs(scores[h], static_cast<int>(e.steps_and_metres(h, 0)), e.steps_and_metres(h, 1), e.words);
      for (size_t k = 0; k < kRerankInputs; ++k) narrowed.terms(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = in[k];
      narrowed.ndtw[static_cast<Eigen::Index>(i)] = e.ndtw[h];
    }
    out.push_back(std::move(narrowed));
  }
  return out;
}

Reranker fit_reranker(const std::vector<RankingExample>& narrowed, const RerankFitOptions& options) {
  if (options.top < 1 || options.units < 1) throw Error("fit reranker: top and units must be at least 1");
  const Standardised data(narrowed, options.sharpness, kRerankInputs);
  const Eigen::Index units = options.units;
  const auto inputs = static_cast<Eigen::Index>(kRerankInputs);
  std::mt19937 random(options.seed);
  std::normal_distribution<double> start(0.0, 0.3);
  Eigen::MatrixXd hidden(units, inputs);
  Eigen::VectorXd output(units);
  for (Eigen::Index i = 0; i < hidden.size(); ++i) hidden.data()[i] = start(random);
  for (Eigen::Index u = 0; u < units; ++u) output[u] = start(random);
  Eigen::VectorXd bias = Eigen::VectorXd::Zero(units), linear = Eigen::VectorXd::Zero(inputs);
  Eigen::MatrixXd m_hidden = Eigen::MatrixXd::Zero(units, inputs), v_hidden = m_hidden;
  Eigen::VectorXd m_bias = bias, v_bias = bias, m_output = bias, v_output = bias, m_linear = linear, v_linear = linear;
  const double n = static_cast<double>(narrowed.size());
  for (int step = 1; step <= options.steps; ++step) {
    Eigen::MatrixXd g_hidden = options.l2 * hidden;
    Eigen::VectorXd g_bias = options.l2 * bias, g_output = options.l2 * output, g_linear = options.l2 * linear;
    for (size_t i = 0; i < data.x.size(); ++i) {
      const Eigen::MatrixXd& x = data.x[i];
      const Eigen::MatrixXd h = ((x * hidden.transpose()).rowwise() + bias.transpose()).array().tanh().matrix();
      const Eigen::VectorXd g_score = (softmax(h * output + x * linear) - data.target[i]) / n;
      g_output += h.transpose() * g_score;
      g_linear += x.transpose() * g_score;
      const Eigen::MatrixXd g_pre = ((g_score * output.transpose()).array() * (1.0 - h.array().square())).matrix();
      g_hidden += g_pre.transpose() * x;
      g_bias += g_pre.colwise().sum().transpose();
    }
    adam_step(hidden, g_hidden, m_hidden, v_hidden, step, options.learning_rate);
    adam_step(bias, g_bias, m_bias, v_bias, step, options.learning_rate);
    adam_step(output, g_output, m_output, v_output, step, options.learning_rate);
    adam_step(linear, g_linear, m_linear, v_linear, step, options.learning_rate);
  }
  Reranker r;
  r.top = options.top;
  r.mean = as_vector(data.mean);
  r.scale = as_vector(data.scale);
  r.linear = as_vector(linear);
  r.bias = as_vector(bias);
  r.output = as_vector(output);
  for (Eigen::Index u = 0; u < units; ++u) r.hidden.push_back(as_vector(hidden.row(u).transpose()));
  return r;
}

size_t reranked_best(const RankingExample& narrowed, const Reranker& rerank) {
  std::vector<RerankInputs> candidates;
  for (Eigen::Index h = 0; h < narrowed.terms.rows(); ++h) candidates.push_back(row_inputs(narrowed.terms, h));
  return rerank.best(candidates);
}

}  // namespace travel
