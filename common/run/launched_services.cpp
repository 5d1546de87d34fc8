#include "common/run/launched_services.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <fstream>

#include "common/core/error.hpp"

namespace travel {

namespace {

// The user's config with this run's data root, cache, split, scans, map and seed written in.
void write_config(const Config& config, const std::filesystem::path& file) {
  YAML::Node root = YAML::LoadFile(config.source.string());
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  root["data_root"] = std::filesystem::absolute(config.data_root).string();
  if (!config.observations.empty()) root["observations"] = std::filesystem::absolute(config.observations).string();
  root["cache_dir"] = std::filesystem::absolute(config.cache_dir).string();
  root["split"] = config.split;
  root["map"] = config.map;
  if (!config.scans.empty()) root["scans"] = config.scans;
  root["method"]["seed"] = config.method.seed;
  const YAML::Node& retrieval = config.retrieval.options;
  if (retrieval && retrieval.IsMap() && retrieval["use_objects"])
    root["backends"]["retrieval"]["use_objects"] = retrieval["use_objects"].as<bool>();
  std::ofstream(file) << YAML::Dump(root) << "\n";
}

}  // namespace

LaunchedServices::LaunchedServices(const Config& config, const std::filesystem::path& log_dir) {
  std::string pattern = (std::filesystem::temp_directory_path() / "travel-run-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw Error("could not create a temporary directory in " + pattern);
  dir_ = pattern;
  try {
    start(config, log_dir);
  } catch (...) {
    stop();
    throw;
  }
}

LaunchedServices::~LaunchedServices() { stop(); }

void LaunchedServices::start(const Config& config, const std::filesystem::path& logs) {
  const auto config_file = dir_ / "config.yaml";
  write_config(config, config_file);
  std::error_code error;
  const auto bin_dir = std::filesystem::read_symlink("/proc/self/exe", error).parent_path();
  launcher_ = deploy::Process::spawn({.executable = (bin_dir / "travel-launch").string(),
                                      .args = {"--config", config_file.string(), "--ipc-dir", dir_.string(),
                                               "--log-dir", logs.string(), "--bin-dir", bin_dir.string()},
                                      .log_file = logs / "launcher.log"});
  const std::string prefix = "ready coordinator=";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (coordinator_.empty()) {
    auto line = launcher_.read_line(std::chrono::milliseconds(500));
    if (line && line->rfind(prefix, 0) == 0) coordinator_ = line->substr(prefix.size());
    if (!line && (!launcher_.running() || launcher_.stdout_fd() < 0 || launcher_.try_reap() ||
                  std::chrono::steady_clock::now() > deadline))
      throw Error("travel-launch did not get the services ready; see " + (logs / "launcher.log").string() +
                  " and the process logs beside it");
  }
  spdlog::info("services ready (coordinator {}, logs in {})", coordinator_, logs.string());
}

void LaunchedServices::stop() noexcept {
  if (launcher_.running()) {
    const auto status = launcher_.terminate(std::chrono::seconds(30));
    if (!status.success()) spdlog::warn("travel-launch {}", status.describe());
  }
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

}  // namespace travel
