#pragma once
// A run's method and backend options as one thing: flat "key -> value" entries (`map`,
// `method.*`, `backends.<stage>.*`), effective values (defaults filled in, numbers in one
// spelling), and their digest. What decides a result is here; where and how a host reaches its
// model server (base_url, keys, timeouts, concurrency, cache and file locations) is not.
// Every stage request carries the digest of the entries its stage reads; a worker whose own
// differ refuses the request, naming the keys (common/services/options_check.hpp).
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "common/config/config.hpp"

namespace travel {

using OptionEntries = std::map<std::string, std::string>;

OptionEntries run_options(const Config& config);

// The entries one stage's work reads ("landmarks", "retrieval", "paths", "grounding",
// "alignment", "rating", "evaluator").
OptionEntries stage_options(const OptionEntries& run, const std::string& stage);

// A short content hash of the entries.
std::string options_digest(const OptionEntries& entries);

// What summary.json says of them: `options` (every entry), `options_digest`, and the method
// fields a reader looks for first (map, seed, top_k, hypotheses, ranking).
nlohmann::json options_summary_fields(const OptionEntries& run);
// What every summary.json of a run with `config` says of it, in either mode: the fields above
// and `data_root` (absolute: where `travel report` finds the maps).
nlohmann::json run_summary_fields(const Config& config);

// "backends.grounding.threshold is 0.5 here, 0.6 in the run; method.x is unset here, ...".
std::string describe_differences(const OptionEntries& here, const OptionEntries& run);

}  // namespace travel
