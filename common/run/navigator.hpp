#pragma once
// What `travel navigate` and `travel serve` share: checking a navigation request against the
// map, and answering it from one long-lived run (shared_run.hpp), in this process or through
// running services; safe to call from many threads.
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "common/config/config.hpp"
#include "common/core/error.hpp"
#include "common/domain/episode.hpp"
#include "common/env/world.hpp"
#include "common/net/curve.hpp"

namespace travel {

class LoadedPipeline;
class SharedRun;

// A request the map cannot answer: `field` names what is wrong ("scan", "start", ...).
class BadNavigation : public Error {
 public:
  BadNavigation(std::string field, const std::string& message) : Error(message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

inline constexpr size_t kMaxInstructionBytes = 4000;

struct NavigationRequest {
  std::string scan, start, instruction, id = "navigate";
  double heading = 0.0;
};

class Navigator {
 public:
  // In-process: builds the world, the backends and the pipeline of `config` once; `threads`
  // episodes run at once (0: one per core).
  Navigator(const Config& config, int threads);
  // Through running services at `coordinator`.
  Navigator(const Config& config, std::string coordinator, net::CurveSecurity security);
  ~Navigator();

  // Throws BadNavigation for an unknown scan, a start not in it, an empty or over-long
  // instruction.
  Episode episode(const NavigationRequest& request) const;
  // The episode's record in the episodes.jsonl form (its `error` set when it failed).
  nlohmann::json navigate(const Episode& episode) const;

  const World& graphs() const { return *graphs_; }
  const DataRoot& data_root() const { return root_; }

 private:
  DataRoot root_;
  std::unique_ptr<World> graphs_;  // graphs only, for checking requests
  std::unique_ptr<LoadedPipeline> loaded_;
  std::unique_ptr<SharedRun> run_;
};

}  // namespace travel
