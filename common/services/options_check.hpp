#pragma once
// One method per run, whatever each host's config says: a stage worker answers only requests
// made with the options it was started with. A request whose options digest differs from the
// worker's is refused with FAILED_PRECONDITION naming the worker and the differing keys; the
// options do not travel to be used instead, since a worker's config also says which model
// server, keys and files it may use (README, "Running across hosts").
#include <string>

#include "common/pipeline/run_options.hpp"
#include "common/net/worker.hpp"

namespace travel::services {

// `who` names the worker in the refusal ("travel-grounding on host-b, pid 4242, configs/x.yaml").
net::RequestHandler checking_options(net::RequestHandler handler, const OptionEntries& own, const std::string& who);

// Throws net::ServiceError(FAILED_PRECONDITION) when `digest` is set and is not that of `own`.
void require_same_options(const std::string& digest, const OptionEntries& run, const OptionEntries& own,
                          const std::string& who);

}  // namespace travel::services
