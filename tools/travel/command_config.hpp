#pragma once
// The config a command runs with: FILE (default configs/local.yaml, looked for as
// resolve_project_file does) with the command line's data root, observations overlay and
// planning map over it, where given.
#include <filesystem>
#include <optional>
#include <string>

#include "common/config/config.hpp"

namespace travel::cli {

struct DataOverrides {
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;
  std::optional<std::string> map;
};

inline Config command_config(const std::filesystem::path& file, const DataOverrides& overrides) {
  Config config = load_config(resolve_project_file(file.empty() ? "configs/local.yaml" : file));
  if (overrides.data) config.data_root = *overrides.data;
  if (overrides.observations) config.observations = *overrides.observations;
  if (overrides.map) config.map = *overrides.map;
  return config;
}

}  // namespace travel::cli
