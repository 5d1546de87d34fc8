#include "common/method/selection.hpp"

#include <random>

#include "common/core/stable_hash.hpp"

namespace travel {

std::vector<int> select_best(const std::vector<double>& scores, uint64_t seed, const std::string& episode_id,
                             int repeats) {
  if (scores.empty()) return {};
  double best = scores[0];
  for (double s : scores) best = std::max(best, s);
  std::vector<int> tied;
  for (size_t i = 0; i < scores.size(); ++i)
    if (scores[i] == best) tied.push_back(static_cast<int>(i));
  std::vector<int> chosen;
  for (int r = 0; r < repeats; ++r) {
    std::mt19937_64 rng(stable_hash(episode_id + "#" + std::to_string(r), seed ^ 14695981039346656037ull));
    chosen.push_back(tied[rng() % tied.size()]);
  }
  return chosen;
}

}  // namespace travel
