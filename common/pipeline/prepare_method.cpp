#include "common/pipeline/prepare_method.hpp"

#include <memory>

#include "common/core/cache_file.hpp"
#include "common/method/length_prior_cache.hpp"

namespace travel {

void prepare_method(MethodOptions& options, const DataRoot& root, const std::filesystem::path& cache_dir,
                    const std::string& split) {
  if (options.ranking != Ranking::kCombined || options.length_prior) return;
  options.length_prior =
      std::make_shared<const LengthPrior>(fitted_length_prior(root.split(split, options.length_prior_from), cache_subdir(cache_dir, "length-prior")));
}

}  // namespace travel
