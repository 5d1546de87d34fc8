#pragma once
// travel.v1.Status values as the transport builds and prints them.
#include <string>

#include "travel/v1/envelope.pb.h"

namespace travel::net {

// The message made valid UTF-8 (valid_utf8): a Status with other bytes would not parse.
[[nodiscard]] travel::v1::Status make_status(travel::v1::StatusCode code, std::string message);

// "DEADLINE_EXCEEDED: no reply from service 'echo' after 3 attempts"
[[nodiscard]] std::string describe(const travel::v1::Status& status);

}  // namespace travel::net
