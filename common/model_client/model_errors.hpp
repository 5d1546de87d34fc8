#pragma once
// Failures of a model call. Both are travel::Error, so a pipeline turns them into the
// episode's error record; backends tell them apart to decide between retrying the prompt,
// falling back, or giving up.
#include "common/core/error.hpp"

namespace travel::model {

// The server could not be reached or kept failing (connection error, timeout, 429/5xx after
// every retry) or refused the request (other 4xx).
class ServerError : public Error {
 public:
  using Error::Error;
};

// The server answered, but not in the shape asked for: a body that is not JSON, no
// choices[0].message.content, or content the backend cannot parse.
class MalformedReply : public Error {
 public:
  using Error::Error;
};

}  // namespace travel::model
