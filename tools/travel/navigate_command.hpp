#pragma once
// `travel navigate`: a path for a new instruction in a mapped building, no reference needed.
// Prints the landmarks, the top goals and the chosen path (viewpoint ids with positions and
// floors), or with --json one record in the episodes.jsonl form; --png draws the bird's-eye
// view. In-process by default; --coordinator asks running services (their evaluator must write
// where this host reads: it writes the one-episode run into a temporary directory here).
#include <filesystem>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "common/net/security_flags.hpp"

namespace travel::cli {

struct NavigateArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;
  std::optional<std::string> map;
  std::string scan;
  std::string start;
  double heading = 0.0;
  std::string id = "navigate";  // the record's id; with the seed, what breaks ties between paths
  std::string instruction;
  std::optional<std::filesystem::path> png;
  bool json = false;
  std::optional<std::string> coordinator;
  net::SecurityFlags security;
};

void add_navigate_options(CLI::App& command, NavigateArguments& args);
// 0 with a path; 1 when the episode failed (its error printed); 2 on bad input.
int navigate_command(const NavigateArguments& args);

}  // namespace travel::cli
