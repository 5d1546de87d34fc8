#include "common/services/options_check.hpp"

#include "common/net/service_error.hpp"
#include "travel/v1/pipeline.pb.h"

namespace travel::services {

void require_same_options(const std::string& digest, const OptionEntries& run, const OptionEntries& own,
                          const std::string& who) {
  if (digest.empty() || digest == options_digest(own)) return;
  std::string differences = describe_differences(own, run);
  if (differences.empty()) differences = "options digest " + options_digest(own) + " here, " + digest + " in the run";
  throw net::ServiceError(v1::STATUS_CODE_FAILED_PRECONDITION,
                          who + " was started with other options than the run: " + differences +
                              " (start it with the run's config)");
}

net::RequestHandler checking_options(net::RequestHandler handler, const OptionEntries& own, const std::string& who) {
  return [handler = std::move(handler), own, who, digest = options_digest(own)](std::string_view body) {
    v1::HeaderOnly request;
    if (request.ParseFromArray(body.data(), static_cast<int>(body.size())) &&
        !request.header().options_digest().empty() && request.header().options_digest() != digest) {
      const auto& options = request.header().options();
      require_same_options(request.header().options_digest(), OptionEntries(options.begin(), options.end()), own, who);
    }
    return handler(body);
  };
}

}  // namespace travel::services
