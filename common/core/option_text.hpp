#pragma once
// The --help text of the options several executables share (travel's commands, travel-launch,
// the services), so the same flag reads the same everywhere.
namespace travel::option_text {

inline constexpr const char* kConfig = "YAML config (default configs/local.yaml: embedded backends, no network)";
inline constexpr const char* kObservations =
    "an observations overlay (travel caption --out): its observations/captions and objects files replace the data "
    "root's where it has them (default: the config's observations)";
inline constexpr const char* kData = "data root with mp3d/, r2r/, observations/ (default: the config's data_root)";
inline constexpr const char* kMap = "planning map: connectivity | train_trajectories (default: the config's map)";
inline constexpr const char* kSplit = "R2R split, e.g. val_seen or train: reads r2r/R2R_<split>.json";
inline constexpr const char* kTask =
    "r2r | reverie: the benchmark whose --split file is read (r2r/R2R_<split>.json or reverie/REVERIE_<split>.json) "
    "and how it is scored";
inline constexpr const char* kScans = "only these scans (comma separated)";
inline constexpr const char* kOut = "output directory: episodes.jsonl, summary.json, summary.md";
inline constexpr const char* kBroker = "broker endpoint (default: the config's services.broker)";
inline constexpr const char* kLogLevel = "log level: trace, debug, info, warn, error";

}  // namespace travel::option_text
