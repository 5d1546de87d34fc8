// The configs that deploy/ ships (the systemd hosts' /etc/travel/config.yaml and the Kubernetes
// ConfigMap's config.yaml) pass the real config parser, and run the method and backends of
// configs/local.yaml, so a cluster reproduces the documented results.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "common/config/config.hpp"

namespace travel {
namespace {

const std::filesystem::path kSource = TRAVEL_SOURCE_DIR;

std::string dump(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

void expect_deployable(const std::string& text, const std::string& where) {
  Config config;
  ASSERT_NO_THROW(config = parse_config(text, where)) << where;
  EXPECT_FALSE(config.services.security.server_public_key.empty()) << where << ": no CURVE server key";
  EXPECT_NE(config.services.broker.find("tcp://"), std::string::npos) << where;
  const YAML::Node deployed = YAML::Load(text), local = YAML::LoadFile((kSource / "configs/local.yaml").string());
  for (const char* key : {"method", "backends", "map", "split"})
    EXPECT_EQ(dump(deployed[key]), dump(local[key])) << where << ": '" << key << "' differs from configs/local.yaml";
}

TEST(DeployConfigs, TheSystemdHostsConfigParsesAndMatchesLocalYaml) {
  std::ifstream in(kSource / "deploy/systemd/config.yaml");
  std::stringstream text;
  text << in.rdbuf();
  expect_deployable(text.str(), "deploy/systemd/config.yaml");
}

TEST(DeployConfigs, TheKubernetesConfigMapParsesAndMatchesLocalYaml) {
  const YAML::Node map = YAML::LoadFile((kSource / "deploy/kubernetes/configmap.yaml").string());
  ASSERT_TRUE(map["data"] && map["data"]["config.yaml"]) << "configmap.yaml has no data.config.yaml";
  expect_deployable(map["data"]["config.yaml"].as<std::string>(), "deploy/kubernetes/configmap.yaml config.yaml");
}

}  // namespace
}  // namespace travel
