#pragma once
// The length prior fitted on a training file, kept on disk by the file's content: every
// process of a combined-ranking deployment (the coordinator, the alignment workers) and every
// run needs it, and fitting means parsing the whole file (R2R train: 4 MB of JSON, ~0.2 s).
//
//   <cache_dir>/<key>.prior   key: a hash of the format and the file's bytes
//
// A missing or unreadable cache file is fitted anew and stored (store_cache_file); a cache
// that cannot be written only costs the fit next time.
#include <filesystem>

#include "common/method/length_prior.hpp"

namespace travel {

// Throws travel::Error naming `training_file` when it cannot be read or is not R2R episodes.
LengthPrior fitted_length_prior(const std::filesystem::path& training_file, const std::filesystem::path& cache_dir);

}  // namespace travel
