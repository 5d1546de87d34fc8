#pragma once
// Everything known about one scan: the full connectivity graph (distances for the metrics),
// the map the agent plans on (the full graph or the paper's train-trajectory map) and the
// per-viewpoint observations.
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "common/env/nav_graph.hpp"
#include "common/env/observations.hpp"

namespace travel {

class Scene {
 public:
  // Observations given in memory; their digest is taken from them when first asked.
  Scene(NavGraph full, std::unique_ptr<NavGraph> planning_map, ObservationStore observations);
  // Observations made by `load` at their first use (a process whose term index is cached
  // never parses them); `digest` says what load will give (World: the files' bytes).
  Scene(NavGraph full, std::unique_ptr<NavGraph> planning_map, std::function<ObservationStore()> load,
        std::string digest);
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  const std::string& scan() const { return full_.scan(); }
  const NavGraph& full_graph() const { return full_; }
  // The graph hypotheses are planned on; the full graph unless a separate map was given.
  const NavGraph& planning_map() const { return planning_ ? *planning_ : full_; }
  // Thread-safe; what load throws (a malformed file, named) reaches the caller, and the next
  // call tries again.
  const ObservationStore& observations() const;
  // Identifies the observations (for keys of what is built from them and kept on disk).
  const std::string& observations_digest() const;

 private:
  NavGraph full_;
  std::unique_ptr<NavGraph> planning_;
  std::function<ObservationStore()> load_;
  mutable std::once_flag loaded_;
  mutable ObservationStore observations_;
  mutable std::once_flag digested_;
  mutable std::string digest_;
};

}  // namespace travel
