#include "common/services/stage_worker.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <iostream>
#include <map>

#include "common/model_client/model_activity.hpp"
#include "common/model_client/server_options.hpp"
#include "common/net/termination_signal.hpp"
#include "common/core/option_text.hpp"
#include "common/services/options_check.hpp"
#include "common/net/security_flags.hpp"
#include "common/net/service_process.hpp"
#include "common/services/curve_config.hpp"

namespace travel::services {

namespace {

constexpr std::size_t kRequestsPerModelCall = 4;

// The backend's max_concurrency as its factory reads it (the server options' default when unset).
int backend_max_concurrency(const BackendConfig& backend) {
  const int fallback = model::ServerOptions{}.max_concurrency;
  if (!backend.options || !backend.options.IsMap() || !backend.options["max_concurrency"]) return fallback;
  return std::max(1, backend.options["max_concurrency"].as<int>(fallback));
}

}  // namespace

int stage_worker_main(int argc, char** argv, const std::string& service, StageSelection backends,
                      const HandlerFactory& make_handler) {
  std::filesystem::path config_file = "configs/local.yaml";
  std::optional<std::string> broker, data, map;
  net::SecurityFlags security;
  const net::SecurityRole role{.connects = true};
  CLI::App app{"travel-" + service + ": the TRAVEL " + service + " stage as a Majordomo worker"};
  app.add_option("--config", config_file, travel::option_text::kConfig)->capture_default_str();
  app.add_option("--broker", broker, travel::option_text::kBroker);
  app.add_option("--data", data, travel::option_text::kData);
  app.add_option("--map", map, travel::option_text::kMap);
  net::add_security_flags(app, security, role);
  return net::service_process_main("travel-" + service, app, argc, argv, [&] {
    // Signals are blocked before any thread starts, so every thread inherits that. A signal
    // that arrives while the backends load is remembered and honoured once the worker exists.
    std::atomic<bool> stop_requested{false};
    std::atomic<net::Worker*> serving{nullptr};
    net::TerminationSignalWatcher signals([&](int) {
      stop_requested = true;
      if (net::Worker* w = serving.load()) w->stop();
    });

    StageContext context;
    context.config = load_config(resolve_project_file(config_file));
    if (data) context.config.data_root = *data;
    if (map) context.config.map = *map;
    // Key files and the plain-tcp rule are checked before the world's slow load.
    net::CurveSecurity curve = net::resolve_security(curve_files(context.config.services.security), security, role);
    net::require_curve_off_loopback(curve, broker.value_or(context.config.services.broker), "travel-" + service, false);
    // The backend this stage runs (none for paths, alignment and the evaluator).
    const std::map<std::string, const BackendConfig*> backend_of{{kLandmarksService, &context.config.landmarks},
                                                                 {kRetrievalService, &context.config.retrieval},
                                                                 {kGroundingService, &context.config.grounding},
                                                                 {kRatingService, &context.config.rating}};
    const auto found = backend_of.find(service);
    const BackendConfig* backend = found == backend_of.end() ? nullptr : found->second;
    // Retrieval reads captions for the goal-room term, an embedded grounder its captions and objects.
    const bool with_observations =
        service == kRetrievalService || (backend && backend->kind == "embedded" && service == kGroundingService);
    context.world = std::make_unique<World>(run_data_root(context.config), parse_map_kind(context.config.map),
                                            WorldOptions{with_observations, context.config.cache_dir});
    context.backends = make_backends(context.config, backends);

    net::WorkerOptions options;
    options.broker_endpoint = broker.value_or(context.config.services.broker);
    options.service = service;
    options.heartbeat.interval = std::chrono::milliseconds(context.config.services.heartbeat_ms);
    options.heartbeat.liveness = context.config.services.liveness;
    options.security = std::move(curve);
    options.reconnect_delay = std::min(options.reconnect_delay, options.heartbeat.interval);
    // A model-backed stage holds several requests per call its backend keeps in flight, each on
    // its own thread and answered when done (the backend's max_concurrency bounds the calls over
    // all of them), and reports the model's activity so that a slow model is not taken for a
    // stalled worker. An embedded stage takes batches, one at a time: messages are its cost.
    const bool model_backed = backend && backend->kind != "embedded";
    options.max_batch = model_backed ? 1 : static_cast<std::size_t>(context.config.services.worker_batch);
    if (model_backed) {
      // More requests than calls, so that requests waiting out a Retry-After or a backoff do
      // not leave the model idle; the backend's semaphore still bounds the calls.
      options.concurrency = kRequestsPerModelCall * static_cast<std::size_t>(backend_max_concurrency(*backend));
      options.progress = [] { return model::model_activity(); };
    }

    StageHandler handler = make_handler(context);
    if (auto* each = std::get_if<net::RequestHandler>(&handler)) {
      char host[256] = "?";
      gethostname(host, sizeof host - 1);
      const std::string who = "travel-" + service + " on " + host + " (pid " + std::to_string(getpid()) + ", config " +
                              context.config.source.string() + ")";
      *each = checking_options(std::move(*each), stage_options(run_options(context.config), service), who);
    }
    zmq::context_t zmq_context;
    net::Worker worker = std::visit(
        [&](auto handler) { return net::Worker(zmq_context, options, std::move(handler)); }, std::move(handler));
    serving = &worker;
    if (stop_requested) worker.stop();
    spdlog::info("serving {} through {}", service, options.broker_endpoint);
    std::cout << "started " << service << std::endl;
    worker.run();
    const auto counters = worker.counters();
    spdlog::info("stopped after {} requests ({} failed)", counters.requests_served, counters.handler_failures);
  });
}

}  // namespace travel::services
