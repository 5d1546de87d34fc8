#include "common/net/status.hpp"

#include <utility>

#include "common/core/utf8.hpp"

namespace travel::net {

travel::v1::Status make_status(travel::v1::StatusCode code, std::string message) {
  travel::v1::Status status;
  status.set_code(code);
  status.set_message(valid_utf8(std::move(message)));
  return status;
}

std::string describe(const travel::v1::Status& status) {
  std::string name = travel::v1::StatusCode_Name(status.code());
  constexpr std::string_view kPrefix = "STATUS_CODE_";
  if (name.starts_with(kPrefix)) name.erase(0, kPrefix.size());
  if (status.message().empty()) return name;
  return name + ": " + status.message();
}

}  // namespace travel::net
