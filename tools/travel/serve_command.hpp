#pragma once
// `travel serve --http HOST:PORT`: navigation as an HTTP/JSON service (cpp-httplib), in front
// of running services (--coordinator) or in-process (--in-process).
//   POST /v1/navigate  {"scan", "start", "instruction", "heading"?, "id"?} -> the episode's
//                      record (episodes.jsonl form); 400 {"error", "field"} for bad input,
//                      500 {"error", "record"} when the episode failed
//   GET  /v1/scans     {"scans": [{"scan", "viewpoints"}]}
//   GET  /healthz      {"status": "ok"}
// Loopback only unless --allow-remote, which needs --token-file: then every request must carry
// "Authorization: Bearer <the file's first line>" (401 otherwise). Prints "listening URL" when
// it accepts requests; SIGTERM or SIGINT stops it. A body over --max-body-bytes is a 413 before
// it is read; a client that sends nothing for --read-timeout-s is disconnected. No answer names
// a path of the server's data root.
#include <filesystem>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "common/net/security_flags.hpp"

namespace travel::cli {

struct ServeArguments {
  std::string http = "127.0.0.1:8080";
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;
  std::optional<std::string> map;
  bool in_process = false;
  std::optional<std::string> coordinator;
  bool allow_remote = false;
  std::optional<std::filesystem::path> token_file;
  int threads = 16;
  size_t max_body_bytes = 64 * 1024;
  int read_timeout_s = 5;
  net::SecurityFlags security;
};

void add_serve_options(CLI::App& command, ServeArguments& args);
int serve_command(const ServeArguments& args);

}  // namespace travel::cli
