#pragma once
// The paper's procedure (configs/paper.yaml's method) for tests that pin its behaviour: the
// built-in defaults are configs/local.yaml's.
#include "common/method/method_options.hpp"

namespace travel::testing {

inline MethodOptions paper_method() {
  MethodOptions options;
  options.hypotheses = HypothesisMode::kTopK;
  options.ranking = Ranking::kAlignment;
  options.lazy_round_nodes = 1;
  return options;
}

}  // namespace travel::testing
