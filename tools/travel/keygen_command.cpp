#include "keygen_command.hpp"

#include <iostream>

#include "common/net/curve.hpp"

namespace travel::cli {

void add_keygen_options(CLI::App& command, KeygenArguments& args) {
  command.add_option("--out", args.out, "writes OUT.key (secret, mode 0600) and OUT.pub (public)")->required();
}

int keygen_command(const KeygenArguments& args) {
  const auto keys = net::generate_curve_key_pair();
  net::write_curve_key_pair(args.out, keys);
  std::cout << "wrote " << args.out.string() << ".key (secret) and " << args.out.string() << ".pub (public key "
            << keys.public_key << ")" << std::endl;
  return 0;
}

}  // namespace travel::cli
