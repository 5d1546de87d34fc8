// travel-broker: routes requests from clients to the workers of each service (Majordomo).
// Prints "listening <endpoint>" as its first stdout line once bound; logs go to stderr.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/net/broker.hpp"
#include "common/net/termination_signal.hpp"
#include "common/core/option_text.hpp"
#include "common/services/security_flags.hpp"

int main(int argc, char** argv) {
  travel::net::BrokerOptions options;
  int heartbeat_ms = static_cast<int>(options.heartbeat.interval.count());
  std::string log_level = "info";
  travel::services::SecurityFlags security;

  CLI::App app{"travel-broker: Majordomo broker for the TRAVEL services"};
  app.add_option("--bind", options.endpoint, "endpoint for clients and workers (port * = any)")
      ->capture_default_str();
  app.add_option("--heartbeat-ms", heartbeat_ms, "heartbeat interval in milliseconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--liveness", options.heartbeat.liveness,
                 "heartbeats a worker may miss before it is dropped")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-queued", options.max_queued_requests,
                 "requests per service waiting for a worker before new ones are refused")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  int stall_timeout_ms = static_cast<int>(options.stall_timeout.count());
  int unserved_timeout_ms = static_cast<int>(options.unserved_timeout.count());
  app.add_option("--stall-timeout-ms", stall_timeout_ms,
                 "a worker that reports progress and holds requests without it moving this long is "
                 "dropped and its requests go to another worker")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--unserved-timeout-ms", unserved_timeout_ms,
                 "requests of a service without any worker fail after this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-redeliveries", options.max_redeliveries,
                 "times a request is handed out again after its worker was lost before it fails")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--max-message-bytes", options.max_message_size,
                 "largest frame accepted; bigger ones drop the sender's connection")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--log-level", log_level, travel::option_text::kLogLevel)
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  travel::services::add_security_flags(app, security, {.binds = true});
  CLI11_PARSE(app, argc, argv);
  options.heartbeat.interval = std::chrono::milliseconds(heartbeat_ms);
  options.stall_timeout = std::chrono::milliseconds(stall_timeout_ms);
  options.unserved_timeout = std::chrono::milliseconds(unserved_timeout_ms);

  spdlog::set_default_logger(spdlog::stderr_color_mt("travel-broker"));
  spdlog::set_level(spdlog::level::from_str(log_level));

  try {
    options.security = travel::services::resolve_security({}, security, {.binds = true});
    zmq::context_t context;
    travel::net::Broker broker(context, options);
    travel::net::TerminationSignalWatcher signals([&broker](int signal) {
      spdlog::info("broker: signal {} received; stopping", signal);
      broker.stop();
    });
    std::cout << "listening " << broker.endpoint() << std::endl;
    broker.run();
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    return 1;
  }
  return 0;
}
