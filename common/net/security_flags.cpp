#include "common/net/security_flags.hpp"

namespace travel::net {

void add_security_flags(CLI::App& app, SecurityFlags& flags, SecurityRole role) {
  app.add_option("--secret-key", flags.secret_key,
                 "CURVE secret key file of this process (`travel keygen`; default: services.security.secret_key)");
  if (role.connects)
    app.add_option("--server-public-key", flags.server_public_key,
                   "CURVE public key file of the broker/coordinator (default: services.security.server_public_key)");
  if (role.binds)
    app.add_option("--allow-list", flags.allow_list,
                   "file of the CURVE public keys accepted, one a line (default: services.security.allow_list)");
}

CurveSecurity resolve_security(const CurveFiles& config, const SecurityFlags& flags, SecurityRole role) {
  const auto secret_key = flags.secret_key.value_or(config.secret_key);
  if (secret_key.empty())  // plain; naming a server key or an allow-list without a key pair is an error
    return load_curve_security({{}, flags.server_public_key.value_or(config.server_public_key),
                                     flags.allow_list.value_or(config.allow_list)});
  return load_curve_security({secret_key,
                                   role.connects ? flags.server_public_key.value_or(config.server_public_key) : "",
                                   role.binds ? flags.allow_list.value_or(config.allow_list) : ""});
}

}  // namespace travel::net
