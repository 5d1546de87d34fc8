// `travel caption`: perception once per map node. The configured VLM (backends.captioning)
// describes every viewpoint of the planning map of the selected scans, and the answers are
// written as an observations overlay, OUT/observations/captions/<scan>.json, in the format of
// the data root's captions, with OUT/usage.json beside it (calls, tokens, retries, failures,
// cost). `travel run --observations OUT` then runs on them without asking any model per
// episode. Every answer goes through the reply cache, so a repeated or interrupted
// captioning asks nothing twice.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "command_config.hpp"
#include "commands.hpp"
#include "common/backends/call_estimate.hpp"
#include "common/backends/model_backends.hpp"
#include "common/config/config.hpp"
#include "common/core/error.hpp"
#include "common/core/option_text.hpp"
#include "common/core/progress.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/env/world.hpp"
#include "common/model_client/parallel_for.hpp"

namespace travel::cli {

namespace {

struct CaptionArguments {
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::string> split;
  std::vector<std::string> scans;
  std::optional<std::string> map;
  std::filesystem::path out;
  bool estimate = false;  // print the upper bound of calls and cost, ask nothing
};

struct Target {
  std::string scan;
  ViewpointId viewpoint;
};

struct Failure {
  std::string scan, viewpoint, error;
};

// The scans to caption: --scans, else those of the split's episodes (within the config's scans).
std::vector<std::string> selected_scans(const CaptionArguments& args, const Config& config, const DataRoot& root) {
  if (!args.scans.empty()) return args.scans;
  const std::set<std::string> within(config.scans.begin(), config.scans.end());
  std::set<std::string> scans;
  for (const auto& episode : load_r2r_episodes(root.split(config.split), within)) scans.insert(episode.scan);
  if (scans.empty()) throw Error("no episodes in " + root.split(config.split).string() + " for the selected scans");
  return {scans.begin(), scans.end()};
}

void write_atomically(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  const auto partial = file.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::trunc);
    out << text;
    if (!out) throw Error("could not write " + partial);
  }
  std::filesystem::rename(partial, file);
}

// 0 when every viewpoint was captioned; 1 when some were not (each named; the rest written).
int caption_command(const CaptionArguments& args) {
  if (args.out.empty() && !args.estimate) throw Error("travel caption: --out DIR is required (where the overlay goes)");
  Config config = command_config(args.config, {args.data, {}, args.map});
  if (args.split) config.split = *args.split;
  if (config.captioning.kind != "vlm")
    throw Error(config.source.string() + ": backends.captioning must be {kind: vlm, ...} (the model that captions), not '" +
                config.captioning.kind + "'");
  const DataRoot root(config.data_root);
  const World world(root, parse_map_kind(config.map), {.with_observations = false, .cache_dir = config.cache_dir});

  std::vector<Target> targets;
  const std::vector<std::string> scans = selected_scans(args, config, root);
  for (const auto& scan : scans)
    for (const auto& id : world.scene(scan)->planning_map().ids()) targets.push_back({scan, id});
  if (args.estimate) {
    const CaptionSettings settings = read_caption_settings(config.captioning.options, "backends.captioning");
    const StageEstimate e = estimate_captioning(settings.server, settings.caption, static_cast<int64_t>(targets.size()));
    std::printf("upper bound, asking nothing: no cache hits, every reply max_tokens long (common/backends/call_estimate.hpp)\n"
                "%-10s %12s %16s %18s %12s\n%-10s %12lld %16lld %18lld %12s\n",
                "stage", "calls", "prompt tokens", "completion tokens", "USD", "captioning", static_cast<long long>(e.calls),
                static_cast<long long>(e.prompt_tokens), static_cast<long long>(e.completion_tokens),
                e.priced ? fmt::format("{:.2f}", e.cost_usd).c_str() : "not priced");
    return 0;
  }
  const auto captioner = make_vlm_captioner(config.captioning.options, "backends.captioning", config.cache_dir);
  spdlog::info("captioning {} viewpoints of {} scans, {} requests each ({} views per request)", targets.size(),
               scans.size(), captioner->requests_per_viewpoint(), 24 / captioner->requests_per_viewpoint());

  std::mutex mutex;
  std::map<std::string, nlohmann::json> captions;  // by scan: {viewpoint: text}
  for (const auto& scan : scans) captions[scan] = nlohmann::json::object();
  std::vector<Failure> failures;
  size_t done = 0;
  Progress progress("travel caption", targets.size(), "viewpoints");
  model::parallel_for(targets.size(), captioner->server().max_concurrency, [&](size_t i) {
    const Target& target = targets[i];
    std::string text, error;
    try {
      text = captioner->caption(target.scan, target.viewpoint);
    } catch (const std::exception& e) {
      error = e.what();
    }
    std::lock_guard lock(mutex);
    if (error.empty())
      captions[target.scan][target.viewpoint] = std::move(text);
    else
      failures.push_back({target.scan, target.viewpoint, std::move(error)});
    progress.update(++done, failures.size());
  });
  progress.finish();

  for (const auto& [scan, entries] : captions)
    if (!entries.empty()) write_atomically(args.out / "observations" / "captions" / (scan + ".json"), entries.dump(1) + "\n");
  nlohmann::json usage{{"config", std::filesystem::absolute(config.source).string()},
                       {"data_root", std::filesystem::absolute(config.data_root).string()},
                       {"map", config.map},
                       {"scans", scans},
                       {"viewpoints", targets.size()},
                       {"captioned", targets.size() - failures.size()},
                       {"requests_per_viewpoint", captioner->requests_per_viewpoint()},
                       {"usage", model::to_json(captioner->counters().snapshot())},
                       {"failed", nlohmann::json::array()}};
  for (const auto& f : failures) usage["failed"].push_back({{"scan", f.scan}, {"viewpoint", f.viewpoint}, {"error", f.error}});
  write_atomically(args.out / "usage.json", usage.dump(2) + "\n");

  const auto& u = usage["usage"];
  spdlog::info("captioned {} of {} viewpoints: {} model calls, {} answered from the cache, {} retries, {} failures, "
               "${:.4f} -> {}",
               targets.size() - failures.size(), targets.size(), u["calls"].get<int64_t>(),
               u["cache_hits"].get<int64_t>(), u["retries"].get<int64_t>(), u["failures"].get<int64_t>(),
               u["cost_usd"].get<double>(), (args.out / "observations" / "captions").string());
  for (const auto& f : failures) spdlog::error("viewpoint {} of scan {} was not captioned: {}", f.viewpoint, f.scan, f.error);
  if (!failures.empty())
    spdlog::error("{} of {} viewpoints were not captioned (listed above and in {}); the same command again asks "
                  "only for them (the other answers come from the reply cache)",
                  failures.size(), targets.size(), (args.out / "usage.json").string());
  return failures.empty() ? 0 : 1;
}

}  // namespace

CommandAction add_caption_command(CLI::App& command) {
  const auto args = std::make_shared<CaptionArguments>();
  command.add_option("--config", args->config, "the config whose backends.captioning (kind: vlm) describes the views")
      ->required();
  command.add_option("--data", args->data, option_text::kData);
  command.add_option("--split", args->split, "caption the scans of this split's episodes (default: the config's split)");
  command.add_option("--scans", args->scans, "caption these scans instead (comma-separated)")->delimiter(',');
  command.add_option("--map", args->map, "caption the nodes of this planning map (connectivity | train_trajectories)");
  command.add_option("--out", args->out,
                     "the overlay's folder: OUT/observations/captions/<scan>.json, OUT/usage.json (required unless --estimate)");
  command.add_flag("--estimate", args->estimate,
                   "print an upper bound of the calls, tokens and price of this captioning, and ask nothing");
  return [args] { return caption_command(*args); };
}

}  // namespace travel::cli
