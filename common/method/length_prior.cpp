#include "common/method/length_prior.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "common/method/instruction_cues.hpp"

namespace travel {

int LengthPrior::bin(int words) { return std::clamp(words / kWordsPerBin, 0, kBins - 1); }

LengthPrior LengthPrior::fit(const std::vector<Episode>& training_episodes) {
  LengthPrior prior;
  prior.counts_.assign(kBins, {});
  prior.totals_.assign(kBins, 0.0);
  for (const Episode& e : training_episodes) {
    if (e.reference.empty()) continue;
    const int b = bin(read_cues(e.instruction).words);
    const size_t hops = e.reference.size() - 1;
    if (prior.counts_[b].size() <= hops) prior.counts_[b].resize(hops + 1, 0.0);
    prior.counts_[b][hops] += 1.0;
    prior.totals_[b] += 1.0;
  }
  return prior;
}

double LengthPrior::probability(int words, int hops) const {
  if (counts_.empty() || hops < 0) return kFloor;
  const int b = bin(words);
  const auto& row = counts_[b];
  if (totals_[b] == 0.0 || static_cast<size_t>(hops) >= row.size() || row[hops] == 0.0) return kFloor;
  return row[hops] / totals_[b];
}

// "length-prior <kWordsPerBin> <kBins>", then per bin a line of its counts by hops.
std::string LengthPrior::serialize() const {
  std::string out = "length-prior " + std::to_string(kWordsPerBin) + " " + std::to_string(kBins) + "\n";
  for (const auto& row : counts_) {
    for (size_t hops = 0; hops < row.size(); ++hops) out += (hops ? " " : "") + std::to_string(static_cast<long long>(row[hops]));
    out += "\n";
  }
  return out;
}

std::optional<LengthPrior> LengthPrior::parse(std::string_view text) {
  const std::string header = "length-prior " + std::to_string(kWordsPerBin) + " " + std::to_string(kBins) + "\n";
  if (!text.starts_with(header)) return std::nullopt;
  text.remove_prefix(header.size());
  LengthPrior prior;
  prior.counts_.assign(kBins, {});
  prior.totals_.assign(kBins, 0.0);
  for (int b = 0; b < kBins; ++b) {
    const size_t end = text.find('\n');
    if (end == std::string_view::npos) return std::nullopt;
    const char* at = text.data();
    const char* const line_end = at + end;
    while (at < line_end) {
      long long count = 0;
      const auto [next, error] = std::from_chars(at, line_end, count);
      if (error != std::errc{} || count < 0) return std::nullopt;
      prior.counts_[b].push_back(static_cast<double>(count));
      prior.totals_[b] += static_cast<double>(count);
      at = next;
      if (at < line_end && *at++ != ' ') return std::nullopt;
    }
    text.remove_prefix(end + 1);
  }
  if (!text.empty()) return std::nullopt;
  return prior;
}

double LengthPrior::log_probability(int words, int hops) const { return std::log(probability(words, hops)); }

}  // namespace travel
