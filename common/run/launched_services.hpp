#pragma once
// Every service of a config started on this host for one run (`travel run --mode services`):
// travel-launch, from beside this executable, starts each process on private ipc:// endpoints
// in a temporary directory, with a copy of the config that carries the run's overrides; it is
// stopped with SIGTERM when this object goes.
#include <filesystem>
#include <string>

#include "common/config/config.hpp"
#include "common/process/process.hpp"

namespace travel {

class LaunchedServices {
 public:
  // Waits until the launcher says the services are ready (at most 5 minutes); throws
  // travel::Error naming the launcher's log otherwise. Their logs go into `log_dir`.
  LaunchedServices(const Config& config, const std::filesystem::path& log_dir);
  ~LaunchedServices();
  LaunchedServices(const LaunchedServices&) = delete;
  LaunchedServices& operator=(const LaunchedServices&) = delete;

  const std::string& coordinator() const { return coordinator_; }

 private:
  void start(const Config& config, const std::filesystem::path& log_dir);
  void stop() noexcept;

  std::filesystem::path dir_;
  deploy::Process launcher_;
  std::string coordinator_;
};

}  // namespace travel
