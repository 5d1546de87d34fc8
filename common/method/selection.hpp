#pragma once
// Step 5: the hypothesis with the highest alignment score wins; ties are broken at random.
// The paper repeats the run three times and reports mean and standard deviation, so the tie
// break of repeat r draws from a generator seeded by (seed, episode id, r): the same choice
// whatever process, thread or order evaluates the episode.
#include <cstdint>
#include <string>
#include <vector>

namespace travel {

// Indices of the hypotheses chosen in each of `repeats` repeats; empty if `scores` is empty.
std::vector<int> select_best(const std::vector<double>& scores, uint64_t seed, const std::string& episode_id,
                             int repeats);

}  // namespace travel
