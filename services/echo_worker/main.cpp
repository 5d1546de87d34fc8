// travel-echo-worker: a Majordomo worker that answers "<name>:<request body>", optionally after
// sleeping (to play a slow or stalled worker) or by failing (to play a broken handler). For tests
// and smoke checks of a broker deployment. Prints "started <name>" as its first stdout line.
#include <atomic>
#include <chrono>
#include <iostream>
#include <stdexcept>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <zmq.hpp>

#include "common/net/service_process.hpp"
#include "common/net/termination_signal.hpp"
#include "common/net/worker.hpp"

int main(int argc, char** argv) {
  travel::net::WorkerOptions options;
  options.service = "echo";
  std::string name = "echo";
  int heartbeat_ms = static_cast<int>(options.heartbeat.interval.count());
  int delay_ms = 0;
  std::string fail_on;

  CLI::App app{"travel-echo-worker: replies <name>:<request body>"};
  app.add_option("--broker", options.broker_endpoint, "broker endpoint")->required();
  app.add_option("--service", options.service, "service to serve")->capture_default_str();
  app.add_option("--name", name, "prefix of every reply")->capture_default_str();
  app.add_option("--delay-ms", delay_ms, "sleep before each reply")->capture_default_str();
  app.add_option("--batch", options.max_batch, "most requests taken at once")->check(CLI::Range(1, 1024))->capture_default_str();
  app.add_option("--concurrency", options.concurrency, "requests handled at once")->check(CLI::Range(1, 1024))->capture_default_str();
  bool report_progress = false;
  app.add_flag("--report-progress", report_progress,
               "heartbeats carry the count of answered requests (a handler that hangs then looks stalled)");
  app.add_option("--fail-on", fail_on, "throw from the handler when the body equals this");
  app.add_option("--heartbeat-ms", heartbeat_ms, "heartbeat interval in milliseconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--liveness", options.heartbeat.liveness, "heartbeats missed before reconnect")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  std::atomic<std::uint64_t> answered{0};
  auto handler = [&](std::string_view body) {
    if (delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ++answered;
    if (!fail_on.empty() && body == fail_on) throw std::runtime_error("asked to fail");
    return name + ":" + std::string(body);
  };
  return travel::net::service_process_main("travel-echo-worker", app, argc, argv, [&] {
    options.heartbeat.interval = std::chrono::milliseconds(heartbeat_ms);
    options.reconnect_delay = std::min(options.reconnect_delay, options.heartbeat.interval);
    if (report_progress) options.progress = [&answered] { return answered.load(); };
    zmq::context_t context;
    travel::net::Worker worker(context, options, handler);
    travel::net::TerminationSignalWatcher signals([&worker](int) { worker.stop(); });
    std::cout << "started " << name << std::endl;
    worker.run();
  });
}
