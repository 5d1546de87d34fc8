// travel-bench-model-calls: N chat completions from T threads through the project's model
// client (common/model_client/openai_client.hpp) against a server (bench/stand_in_model_server.cpp),
// timed. With --no-keep-alive every request opens its own connection, as the client did before
// it kept them (BENCHMARKS.md "Model cost").
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>
#include <vector>

#include "common/model_client/openai_client.hpp"

int main(int argc, char** argv) {
  std::string base_url;
  int requests = 2000, threads = 16, max_concurrency = 8;
  bool no_keep_alive = false;
  CLI::App app{"travel-bench-model-calls: timed chat completions through the model client"};
  app.add_option("--base-url", base_url, "e.g. http://127.0.0.1:8000/v1")->required();
  app.add_option("--requests", requests)->capture_default_str();
  app.add_option("--threads", threads)->capture_default_str();
  app.add_option("--max-concurrency", max_concurrency)->capture_default_str();
  app.add_flag("--no-keep-alive", no_keep_alive, "a connection per request");
  CLI11_PARSE(app, argc, argv);

  travel::model::ServerOptions options;
  options.base_url = base_url;
  options.model = "stand-in";
  options.max_concurrency = max_concurrency;
  options.keep_alive = !no_keep_alive;
  travel::model::OpenAiClient client(options, nullptr);
  std::atomic<int> next{0}, failed{0};
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t)
    workers.emplace_back([&] {
      for (int i = next++; i < requests; i = next++) {
        try {
          client.chat({{"user", {travel::model::ContentPart::text("Landmarks: a chair " + std::to_string(i))}}});
        } catch (const std::exception&) {
          ++failed;
        }
      }
    });
  for (auto& w : workers) w.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << requests << " requests (" << failed << " failed) in " << seconds << " s, keep_alive "
            << (no_keep_alive ? "off" : "on") << ", max_concurrency " << max_concurrency << std::endl;
  return failed == 0 ? 0 : 1;
}
