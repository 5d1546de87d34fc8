// travel-coordinator: takes runs from clients and streams their episodes through the stages.
// Prints "listening <endpoint>" on stdout once clients can connect.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <iostream>
#include <optional>

#include "common/pipeline/prepare_method.hpp"
#include "common/config/config.hpp"
#include "common/net/termination_signal.hpp"
#include "common/services/coordinator.hpp"
#include "common/services/run_journal.hpp"
#include "common/core/option_text.hpp"
#include "common/net/security_flags.hpp"
#include "common/net/service_process.hpp"
#include "common/services/curve_config.hpp"

int main(int argc, char** argv) {
  std::filesystem::path config_file = "configs/local.yaml";
  std::optional<std::string> bind, broker, data;
  travel::net::SecurityFlags security;
  const travel::net::SecurityRole role{.binds = true, .connects = true};
  CLI::App app{"travel-coordinator: streams submitted episodes through the TRAVEL stage services"};
  app.add_option("--config", config_file, travel::option_text::kConfig)->capture_default_str();
  app.add_option("--bind", bind, "endpoint clients connect to (default: the config's services.coordinator)");
  app.add_option("--broker", broker, travel::option_text::kBroker);
  app.add_option("--data", data, travel::option_text::kData);
  travel::net::add_security_flags(app, security, role);
  return travel::net::service_process_main("travel-coordinator", app, argc, argv, [&] {
    std::atomic<bool> stop_requested{false};
    std::atomic<travel::services::Coordinator*> serving{nullptr};
    travel::net::TerminationSignalWatcher signals([&](int) {
      stop_requested = true;
      if (auto* c = serving.load()) c->stop();
    });
    const travel::Config config = travel::load_config(travel::resolve_project_file(config_file));
    travel::services::CoordinatorOptions options;
    options.bind = bind.value_or(config.services.coordinator);
    options.broker = broker.value_or(config.services.broker);
    options.window = config.services.window;
    options.grounding_batch_nodes = config.services.grounding_batch_nodes;
    options.journal_dir = travel::services::journal_dir_of(config);
    options.retry.timeout = std::chrono::milliseconds(config.services.request_timeout_ms);
    options.retry.max_attempts = config.services.request_retries;
    options.retry.deadline = std::chrono::milliseconds(config.services.request_deadline_ms);
    options.method = config.method;
    options.run_options = travel::run_options(config);
    // Lazy grounding bounds the combined score, which needs the length prior.
    if (options.method.lazy_grounding) travel::prepare_method(options.method, travel::DataRoot(data.value_or(config.data_root.string())),
                                                                config.cache_dir);
    options.security = travel::net::resolve_security(curve_files(config.services.security), security, role);
    zmq::context_t context;
    travel::services::Coordinator coordinator(context, options);
    serving = &coordinator;
    if (stop_requested) coordinator.stop();
    spdlog::info("accepting runs on {}, stages through {}", coordinator.endpoint(), options.broker);
    std::cout << "listening " << coordinator.endpoint() << std::endl;
    coordinator.run();
  });
}
