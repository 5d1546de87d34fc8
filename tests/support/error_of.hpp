#pragma once
// The message of the travel::Error that `f` throws, or "" when it throws none.
#include <functional>
#include <string>

#include "common/core/error.hpp"

namespace travel::testing {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace travel::testing
