// `travel submit` against a CURVE coordinator on loopback (the broker side of CURVE is tested in
// net_curve_test.cpp and across hosts in cli/multi_host.sh): a client without keys and one whose
// key is not on the allow-list are each told why at once, naming the coordinator (and the key),
// and exit 2 long before their --timeout-s; the client with an allowed key runs the whole split.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include "tests/support/service_processes.hpp"

namespace travel::testing {
namespace {

using namespace std::chrono_literals;

std::string public_key_of(const std::filesystem::path& pub) {
  std::ifstream in(pub);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') return line;
  return {};
}

TEST(ServicesCurveSubmit, AClientWithoutKeysOrWithAStrangersKeyIsToldWhyAndTheAllowedOneRuns) {
  TRAVEL_SKIP_WITHOUT_GLOVE();
  TempDir dir;
  const auto world = make_demo_world(dir);
  for (const std::string name : {"server", "client", "stranger"}) {
    const auto keygen = run_travel({"keygen", "--out", dir.file("keys/" + name)}, dir.file("keygen.stderr"));
    ASSERT_EQ(keygen.status, 0) << keygen.output();
  }
  dir.write("keys/allowed", "# the servers and the client\n" + public_key_of(dir.file("keys/server.pub")) + "\n" +
                                public_key_of(dir.file("keys/client.pub")) + "\n");
  const auto config = write_services_config(dir, {.data_root = world, .workers = "{grounding: 1}"});
  std::ofstream(config, std::ios::app) << "  security:\n    secret_key: " << dir.file("keys/server.key")
                                       << "\n    server_public_key: " << dir.file("keys/server.pub")
                                       << "\n    allow_list: " << dir.file("keys/allowed") << "\n";
  auto services = launch_services(dir, config);
  const std::vector<std::string> submit = {"submit", "--coordinator", services.coordinator, "--data", world.string(),
                                           "--split", "val_seen", "--timeout-s", "60"};
  auto with = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> args = submit;
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), {"--out", dir.file(out)});
    return args;
  };

  // No keys: plain against CURVE.
  auto started = std::chrono::steady_clock::now();
  const auto plain = run_travel(with({}, "plain"), dir.file("plain.stderr"), 90s);
  EXPECT_LT(std::chrono::steady_clock::now() - started, 30s) << "waited for its timeout instead of saying why";
  EXPECT_EQ(plain.status, 2) << plain.output();
  EXPECT_NE(plain.output().find("the coordinator at " + services.coordinator + " uses another security mechanism"),
            std::string::npos)
      << plain.output();
  EXPECT_NE(plain.output().find("--secret-key"), std::string::npos) << plain.output();

  // A key pair the coordinator does not allow.
  const std::string stranger_key = public_key_of(dir.file("keys/stranger.pub"));
  started = std::chrono::steady_clock::now();
  const auto stranger = run_travel(with({"--secret-key", dir.file("keys/stranger.key"), "--server-public-key",
                                         dir.file("keys/server.pub")},
                                        "stranger"),
                                   dir.file("stranger.stderr"), 90s);
  EXPECT_LT(std::chrono::steady_clock::now() - started, 30s) << "waited for its timeout instead of saying why";
  EXPECT_EQ(stranger.status, 2) << stranger.output();
  EXPECT_NE(stranger.output().find("the coordinator at " + services.coordinator + " refused this client's CURVE key " +
                                   stranger_key),
            std::string::npos)
      << stranger.output();
  EXPECT_NE(services.log("coordinator").find("with public key " + stranger_key), std::string::npos)
      << services.log("coordinator");

  // The allowed key: the whole run, and the refusals cost it nothing.
  const auto allowed = run_travel(with({"--secret-key", dir.file("keys/client.key"), "--server-public-key",
                                        dir.file("keys/server.pub")},
                                       "allowed"),
                                  dir.file("allowed.stderr"));
  EXPECT_EQ(allowed.status, 0) << allowed.output();
  EXPECT_NE(allowed.stdout.find("15 episodes (0 errors)"), std::string::npos) << allowed.stdout;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "plain" / "episodes.jsonl"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "stranger" / "episodes.jsonl"));
  EXPECT_EQ(services.stop(), 0);
}

}  // namespace
}  // namespace travel::testing
