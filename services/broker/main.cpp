// travel-broker: routes requests from clients to the workers of each service (Majordomo).
// Prints "listening <endpoint>" as its first stdout line once bound; logs go to stderr.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/net/broker.hpp"
#include "common/net/termination_signal.hpp"
#include "common/core/option_text.hpp"
#include "common/net/security_flags.hpp"
#include "common/net/service_process.hpp"

int main(int argc, char** argv) {
  travel::net::BrokerOptions options;
  int heartbeat_ms = static_cast<int>(options.heartbeat.interval.count());
  travel::net::SecurityFlags security;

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
  travel::net::add_security_flags(app, security, {.binds = true});
  return travel::net::service_process_main("travel-broker", app, argc, argv, [&] {
    options.heartbeat.interval = std::chrono::milliseconds(heartbeat_ms);
    options.stall_timeout = std::chrono::milliseconds(stall_timeout_ms);
    options.unserved_timeout = std::chrono::milliseconds(unserved_timeout_ms);
    options.security = travel::net::resolve_security({}, security, {.binds = true});
    zmq::context_t context;
    travel::net::Broker broker(context, options);
    travel::net::TerminationSignalWatcher signals([&broker](int signal) {
      spdlog::info("broker: signal {} received; stopping", signal);
      broker.stop();
    });
    std::cout << "listening " << broker.endpoint() << std::endl;
    broker.run();
  });
}
