#pragma once
// `travel retrieve`: the top-k nodes of a scan's planning map for one landmark, with their
// scores, printed and optionally drawn on the bird's-eye view (the paper's Figure 3 in spirit).
#include <filesystem>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace travel::cli {

struct RetrieveArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::string> map;
  std::string scan;
  std::string landmark;
  int top_k = 5;
  std::optional<std::filesystem::path> png;
};

void add_retrieve_options(CLI::App& command, RetrieveArguments& args);
int retrieve_command(const RetrieveArguments& args);

}  // namespace travel::cli
