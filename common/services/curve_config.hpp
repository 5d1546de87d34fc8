#pragma once
#include "common/config/config.hpp"
#include "common/net/curve.hpp"

namespace travel {

// services.security's key files, as the net layer reads them.
inline net::CurveFiles curve_files(const ServicesConfig::Security& security) {
  return {security.secret_key, security.server_public_key, security.allow_list};
}

}  // namespace travel
