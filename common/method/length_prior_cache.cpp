#include "common/method/length_prior_cache.hpp"

#include "common/core/cache_file.hpp"
#include "common/core/file_bytes.hpp"
#include "common/core/stable_hash.hpp"
#include "common/env/r2r_episodes.hpp"

namespace travel {

namespace {
// Bump when LengthPrior::fit counts differently.
constexpr std::string_view kFormat = "length-prior 1";
}  // namespace

LengthPrior fitted_length_prior(const std::filesystem::path& training_file, const std::filesystem::path& cache_dir) {
  const std::string bytes = read_file_bytes(training_file);
  return read_or_build_cache(
      cache_dir, fast_content_hash({kFormat, bytes}) + ".prior", "length prior",
      [&] { return LengthPrior::fit(parse_r2r_episodes(bytes, training_file.string())); },
      LengthPrior::parse,
      [](const LengthPrior& prior) { return prior.serialize(); });
}

}  // namespace travel
