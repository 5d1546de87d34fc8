#pragma once
// The start-up every service process shares (broker, coordinator, stage workers, evaluator,
// echo worker): the same --log-level, logs on stderr, and the same exit codes.
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace travel::net {

inline constexpr int kExitFailed = 2;  // a usage error, or a failure at start or while serving

// Adds --log-level to `app`, parses the command line (CLI11 prints what is wrong; --help
// exits 0), logs to stderr as `name`, then runs `serve`: exits 0 when it returns, kExitFailed
// when the command line is wrong or `serve` throws (its error logged).
int service_process_main(const std::string& name, CLI::App& app, int argc, char** argv,
                         const std::function<void()>& serve);

}  // namespace travel::net
