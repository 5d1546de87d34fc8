#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace travel::cli {

// travel fit-ranking: fits the combined ranking's weights on a training split (ranking_fit.hpp)
// and writes the config with them.
struct FitRankingArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;
  std::string split = "train";
  std::vector<std::string> scans;
  std::vector<std::string> fixed;  // terms kept at the config's weight
  std::filesystem::path out;
};

void add_fit_ranking_options(CLI::App& command, FitRankingArguments& args);
int fit_ranking_command(const FitRankingArguments& args);

}  // namespace travel::cli
