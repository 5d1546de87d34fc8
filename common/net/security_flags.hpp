#pragma once
// The CURVE flags every service process takes (--secret-key, --server-public-key,
// --allow-list), each overriding the config's services.security.<key>.
#include <filesystem>
#include <optional>

#include <CLI/CLI.hpp>

#include "common/net/curve.hpp"

namespace travel::net {

struct SecurityFlags {
  std::optional<std::filesystem::path> secret_key, server_public_key, allow_list;
};

struct SecurityRole {
  bool binds = false;     // takes --allow-list
  bool connects = false;  // takes --server-public-key
};

void add_security_flags(CLI::App& app, SecurityFlags& flags, SecurityRole role);

// The configured files with the flags over them, read (throws travel::Error naming the file);
// only the files the role uses are read, so one config serves servers and workers alike.
CurveSecurity resolve_security(const CurveFiles& configured, const SecurityFlags& flags, SecurityRole role);

}  // namespace travel::net
