#include "common/method/rerank.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace travel {

RerankInputs rerank_inputs(double score, int hops, double metres, int words) {
  const double log_metres = std::log(std::max(metres, 0.5));
  return {score, static_cast<double>(hops), log_metres, log_metres * std::log(std::max(words, 1))};
}

std::string Reranker::shape_error() const {
  const auto inputs = [](const std::vector<double>& v) { return v.size() == kRerankInputs; };
  if (!inputs(mean) || !inputs(scale) || !inputs(linear))
    return "mean, scale and linear must have one number per input (" + std::to_string(kRerankInputs) + ")";
  if (bias.size() != hidden.size() || output.size() != hidden.size())
    return "hidden has " + std::to_string(hidden.size()) + " rows, bias " + std::to_string(bias.size()) +
           " and output " + std::to_string(output.size()) + ": one each per unit";
  for (size_t u = 0; u < hidden.size(); ++u)
    if (!inputs(hidden[u]))
      return "hidden row " + std::to_string(u + 1) + " has " + std::to_string(hidden[u].size()) + " weights, not " +
             std::to_string(kRerankInputs);
  for (double s : scale)
    if (!(s > 0)) return "scale must be positive";
  return "";
}

double Reranker::score(const RerankInputs& inputs) const {
  RerankInputs z{};
  double out = 0;
  for (size_t k = 0; k < kRerankInputs; ++k) {
    z[k] = (inputs[k] - mean[k]) / scale[k];
    out += linear[k] * z[k];
  }
  for (size_t u = 0; u < hidden.size(); ++u) {
    double a = bias[u];
    for (size_t k = 0; k < kRerankInputs; ++k) a += hidden[u][k] * z[k];
    out += output[u] * std::tanh(a);
  }
  return out;
}

size_t Reranker::best(const std::vector<RerankInputs>& candidates) const {
  size_t best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < candidates.size(); ++c)
    if (const double s = score(candidates[c]); s > best_score) best = c, best_score = s;
  return best;
}

Reranker fitted_reranker() {
  Reranker r;
  r.top = 3;
  r.mean = {9.716, 5.0661, 2.2705, 7.2615};
  r.scale = {2.1101, 0.87332, 0.32923, 1.6319};
  r.linear = {0.85235, 0.15522, 0.17095, 0.4448};
  r.bias = {0.1699, -0.01093, -0.40638, -0.031804, -0.6217, -0.18783, -0.032386, 0.22622};
  r.output = {-0.49541, -0.14345, -0.44308, -0.269, -0.95551, -0.65228, -0.26996, -0.8218};
  r.hidden = {
      {-0.21318, 0.13108, 0.089394, -0.35939},
      {-0.1181, -0.032249, -0.0046433, -0.055197},
      {0.079919, -0.29419, 0.065532, -0.11654},
      {-0.20599, -0.038802, -0.0042659, -0.069115},
      {-0.060664, 0.21941, 0.62796, -0.29891},
      {0.17093, 0.4994, 0.2779, 0.050405},
      {-0.20643, -0.037818, -0.0059159, -0.068621},
      {-0.027461, -0.24895, 0.72302, 0.30477},
  };
  return r;
}

std::vector<size_t> best_scoring(const std::vector<double>& scores, size_t top) {
  std::vector<size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] > scores[b]; });
  order.resize(std::min(top, order.size()));
  return order;
}

}  // namespace travel
