#pragma once
// `travel caption`: perception once per map node. The configured VLM (backends.captioning)
// describes every viewpoint of the planning map of the selected scans, and the answers are
// written as an observations overlay, OUT/observations/captions/<scan>.json, in the format of
// the data root's captions, with OUT/usage.json beside it (calls, tokens, retries, failures,
// cost). `travel run --observations OUT` then runs on them without asking any model per
// episode. Every answer goes through the reply cache, so a repeated or interrupted
// captioning asks nothing twice.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace travel::cli {

struct CaptionArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::string> split;
  std::vector<std::string> scans;
  std::optional<std::string> map;
  std::filesystem::path out;
  bool estimate = false;  // print the upper bound of calls and cost, ask nothing
};

void add_caption_options(CLI::App& command, CaptionArguments& args);
// 0 when every viewpoint was captioned; 1 when some were not (each named; the rest written).
int caption_command(const CaptionArguments& args);

}  // namespace travel::cli
