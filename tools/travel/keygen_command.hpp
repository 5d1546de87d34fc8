#pragma once
// `travel keygen --out PREFIX`: a CURVE key pair for services.security, PREFIX.key (the secret
// key, mode 0600) and PREFIX.pub (the public key, for the servers' allow-list).
#include <filesystem>

#include <CLI/CLI.hpp>

namespace travel::cli {

struct KeygenArguments {
  std::filesystem::path out;
};

void add_keygen_options(CLI::App& command, KeygenArguments& args);
int keygen_command(const KeygenArguments& args);

}  // namespace travel::cli
