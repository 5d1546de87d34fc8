#pragma once
// When to try a failed model request again: exponential backoff with jitter, unless the
// server said when (Retry-After).
#include <chrono>
#include <optional>
#include <random>
#include <string>

#include "common/model_client/server_options.hpp"

namespace travel::model {

// Retry-After as delta-seconds ("3") or an HTTP-date ("Wed, 21 Oct 2015 07:28:00 GMT");
// nullopt when absent or unreadable. A date in the past is zero.
std::optional<std::chrono::milliseconds> parse_retry_after(const std::string& value,
                                                           std::chrono::system_clock::time_point now =
                                                               std::chrono::system_clock::now());

// The wait before retry `retry` (1 = the first retry): the server's Retry-After capped at
// policy.retry_after_max_ms when given; otherwise min(max, initial * 2^(retry-1)) scaled by a
// uniform factor in [0.5, 1] so that many clients do not retry in step.
std::chrono::milliseconds backoff_delay(const RetryPolicy& policy, int retry,
                                        std::optional<std::chrono::milliseconds> retry_after, std::mt19937_64& rng);

}  // namespace travel::model
