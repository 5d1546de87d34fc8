// travel-bench-broker-roundtrip: requests per second through a running broker and its echo
// workers (bench/broker_roundtrip.sh starts them). Keeps --in-flight requests of --bytes each
// in flight until --requests have completed, and prints one line of results.
#include <chrono>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>
#include <zmq.hpp>

#include "common/net/client.hpp"

int main(int argc, char** argv) {
  std::string broker;
  std::string service = "echo";
  int requests = 20000;
  int in_flight = 64;
  int bytes = 200;
  CLI::App app{"travel-bench-broker-roundtrip: echo requests per second through a broker"};
  app.add_option("--broker", broker, "broker endpoint")->required();
  app.add_option("--service", service, "service to ask")->capture_default_str();
  app.add_option("--requests", requests, "requests in all")->capture_default_str();
  app.add_option("--in-flight", in_flight, "requests kept in flight")->capture_default_str();
  app.add_option("--bytes", bytes, "request body size")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  zmq::context_t context;
  travel::net::ClientOptions options;
  options.broker_endpoint = broker;
  options.retry.timeout = std::chrono::milliseconds(10000);
  travel::net::Client client(context, options);
  const std::string body(static_cast<std::size_t>(bytes), 'x');
  // Warm up: the workers' first request, and the connections.
  for (int i = 0; i < 10; ++i) client.request(service, body);

  const auto start = std::chrono::steady_clock::now();
  int sent = 0, done = 0, failed = 0;
  while (done < requests) {
    while (sent < requests && static_cast<int>(client.in_flight()) < in_flight) {
      client.send(service, body);
      ++sent;
    }
    for (const auto& reply : client.poll(std::chrono::milliseconds(1000))) {
      ++done;
      if (!reply.ok()) ++failed;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("requests %d in_flight %d bytes %d: %.3f s, %.0f requests/s, %.1f us/request, %d failed\n", requests,
              in_flight, bytes, seconds, requests / seconds, seconds * 1e6 / requests, failed);
  return failed == 0 ? 0 : 1;
}
