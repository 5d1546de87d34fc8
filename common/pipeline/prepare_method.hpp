#pragma once
// What a method needs before its first episode, read from the data root.
#include <filesystem>
#include <string>

#include "common/env/data_root.hpp"
#include "common/method/method_options.hpp"

namespace travel {

// Fits the length prior on `split` of the data root (of the task options.length_prior_from
// names) when the ranking needs one; throws
// travel::Error naming the file when it is missing.
// The length prior is kept in cache_dir/length-prior (empty: not kept).
void prepare_method(MethodOptions& options, const DataRoot& root, const std::filesystem::path& cache_dir,
                    const std::string& split = "train");

}  // namespace travel
