#include "common/net/service_process.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <exception>

#include "common/core/option_text.hpp"

namespace travel::net {

int service_process_main(const std::string& name, CLI::App& app, int argc, char** argv,
                         const std::function<void()>& serve) {
  std::string log_level = "info";
  app.add_option("--log-level", log_level, option_text::kLogLevel)
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitFailed;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt(name));
  spdlog::set_level(spdlog::level::from_str(log_level));
  try {
    serve();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitFailed;
  }
  return 0;
}

}  // namespace travel::net
