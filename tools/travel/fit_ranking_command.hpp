#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace travel::cli {

// travel fit-ranking: fits the combined ranking's weights on a training split (ranking_fit.hpp)
// and writes the config with them. --task reverie fits on REVERIE's split: the right hypotheses
// are those from whose end the target is seen (the shorter the better), and perception reads
// captions only, as a REVERIE run's does.
struct FitRankingArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;
  std::string split = "train";
  std::string task = "r2r";  // reverie: fit on REVERIE's split, each hypothesis scored by its SPL
  std::vector<std::string> scans;
  std::vector<std::string> fixed;  // terms kept at the config's weight
  std::filesystem::path out;
};

void add_fit_ranking_options(CLI::App& command, FitRankingArguments& args);
int fit_ranking_command(const FitRankingArguments& args);

}  // namespace travel::cli
