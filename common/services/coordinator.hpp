#pragma once
// The coordinator takes runs from clients and streams their episodes through the stage
// services, at most `window` in flight, each episode driven by its EpisodeFlow; it fans a
// grounding round out in batches across the grounding workers and hands each finished episode
// to the evaluator, whose record of it goes back to the run's client. A stage that fails for
// good turns the episode into an error record: every submitted episode ends as a result or an
// explicit error. A run survives a restart of the coordinator (its journal) and of the
// evaluator.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include <zmq.hpp>

#include "common/net/client.hpp"
#include "common/pipeline/run_options.hpp"

namespace travel::services {

inline constexpr const char* kEvaluatorService = "evaluator";

struct CoordinatorOptions {
  std::string bind;    // where clients connect (ROUTER)
  std::string broker;  // where the stage services and the evaluator are reached
  int window = 512;    // episodes in flight at once, over all runs
  int grounding_batch_nodes = 8;  // nodes per grounding request
  std::filesystem::path journal_dir;  // the runs' journals (journal_dir_of(config))
  std::chrono::milliseconds status_interval{5000};  // a "load:" log line this often while busy
  net::RetryPolicy retry;
  MethodOptions method;
  // The run's method and backend options (run_options(config)): every stage request carries
  // its stage's, and the evaluator records them.
  OptionEntries run_options;
  // One key pair for both sides: CURVE server to the clients (allow_list) and CURVE client of
  // the broker (server_public_key); plain (loopback only) when not enabled.
  net::CurveSecurity security;
};

class Coordinator {
 public:
  Coordinator(zmq::context_t& context, CoordinatorOptions options);
  ~Coordinator();
  Coordinator(const Coordinator&) = delete;
  Coordinator& operator=(const Coordinator&) = delete;

  // The endpoint clients connect to (resolved when `bind` used an ephemeral port).
  std::string endpoint() const;
  void run();
  void stop() noexcept { stopping_ = true; }

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> stopping_{false};
};

}  // namespace travel::services
