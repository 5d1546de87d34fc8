#pragma once
// `travel retrieve`: the top-k nodes of a scan's planning map for one landmark, with their
// scores, printed and optionally drawn on the bird's-eye view (the paper's Figure 3 in spirit);
// with --relevant-near, their precision; with --episodes, the mean Precision@k of the last
// landmarks of a run (the paper's Table 1; common/eval/retrieval_precision.hpp).
#include <filesystem>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace travel::cli {

struct RetrieveArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;
  std::optional<std::string> map;
  std::string scan;
  std::string landmark;
  int top_k = 5;
  std::optional<std::filesystem::path> png;
  std::optional<std::string> relevant_near;     // a goal viewpoint: print precision at top-k
  std::optional<std::filesystem::path> episodes;  // a run's episodes.jsonl: the paper's Table 1
};

void add_retrieve_options(CLI::App& command, RetrieveArguments& args);
int retrieve_command(const RetrieveArguments& args);

}  // namespace travel::cli
