#pragma once
// The whole main of a stage service: read the config, build the stage's backend, serve it
// through the broker until SIGINT/SIGTERM. Prints "started <service>" once serving.
//
//   travel-<stage> [--config FILE] [--broker ENDPOINT] [--data DIR] [--map KIND] [--log-level L]
#include <functional>
#include <memory>
#include <string>
#include <variant>

#include "common/config/config.hpp"
#include "common/env/world.hpp"
#include "common/net/worker.hpp"
#include "common/backends/backend_factory.hpp"

namespace travel::services {

struct StageContext {
  Config config;
  std::unique_ptr<World> world;
  BackendSet backends;
};

// A handler of one request at a time, or of a whole batch (the evaluator's, to sync once).
using StageHandler = std::variant<net::RequestHandler, net::BatchHandler>;
using HandlerFactory = std::function<StageHandler(const StageContext&)>;

int stage_worker_main(int argc, char** argv, const std::string& service, StageSelection backends,
                      const HandlerFactory& make_handler);

}  // namespace travel::services
