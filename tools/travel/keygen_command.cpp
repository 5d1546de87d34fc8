// `travel keygen --out PREFIX`: a CURVE key pair for services.security, PREFIX.key (the secret
// key, mode 0600) and PREFIX.pub (the public key, for the servers' allow-list).
#include <iostream>

#include "commands.hpp"
#include "common/net/curve.hpp"

namespace travel::cli {

namespace {

struct KeygenArguments {
  std::filesystem::path out;
};

int keygen_command(const KeygenArguments& args) {
  const auto keys = net::generate_curve_key_pair();
  net::write_curve_key_pair(args.out, keys);
  std::cout << "wrote " << args.out.string() << ".key (secret) and " << args.out.string() << ".pub (public key "
            << keys.public_key << ")" << std::endl;
  return 0;
}

}  // namespace

CommandAction add_keygen_command(CLI::App& command) {
  const auto args = std::make_shared<KeygenArguments>();
  command.add_option("--out", args->out, "writes OUT.key (secret, mode 0600) and OUT.pub (public)")->required();
  return [args] { return keygen_command(*args); };
}

}  // namespace travel::cli
