#pragma once
// The run configuration (configs/*.yaml). Every field has a default, so a config names only
// what it changes; unknown keys are rejected with the key's path so typos do not go unseen.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/core/cache_file.hpp"
#include "common/env/data_root.hpp"
#include "common/config/stage_services.hpp"
#include "common/method/method_options.hpp"

namespace travel {

struct BackendConfig {
  std::string kind = "embedded";
  YAML::Node options;  // the backend's own fields, read by its factory
};

struct ServicesConfig {
  std::string broker = "tcp://127.0.0.1:5555";       // where workers and the coordinator connect
  std::string coordinator = "tcp://127.0.0.1:5556";  // where clients submit episodes
  std::string evaluator = "tcp://127.0.0.1:5557";    // where the coordinator hands results
  std::map<std::string, int> workers{{kLandmarksService, 1}, {kRetrievalService, 1}, {kPathsService, 1},
                                     {kGroundingService, 2}, {kAlignmentService, 1}, {kRatingService, 1}};
  int heartbeat_ms = 1000;
  int liveness = 3;
  int request_timeout_ms = 10000;  // a stalled worker's requests go elsewhere after this long
  int request_retries = 3;         // times a request's worker may be lost before it fails
  int request_deadline_ms = 0;     // end to end per stage request; 0: none (queueing is not failure)
  int window = 512;  // episodes in flight in the coordinator
  int grounding_batch_nodes = 8;  // nodes per grounding request (all landmarks each)
  int worker_batch = 32;  // requests a worker (stages and evaluator) takes in one message
  std::string log_dir = "out/logs";
  // CURVE key files (`travel keygen`); all empty: plain sockets, allowed on loopback and ipc:// only.
  struct Security {
    std::filesystem::path secret_key;         // this process's PREFIX.key
    std::filesystem::path server_public_key;  // the broker's and coordinator's PREFIX.pub (to connect)
    std::filesystem::path allow_list;         // broker and coordinator: the public keys they accept
  } security;
  std::string journal_dir;  // the coordinator's and the evaluator's run journals; empty: <cache_dir>/journals
};

struct Config {
  std::filesystem::path source;  // the file it was read from, empty for defaults
  std::filesystem::path data_root = "../shared/data";
  std::filesystem::path observations;  // an observations overlay (`travel caption --out`); empty: none
  std::string split = "val_seen";
  std::vector<std::string> scans;   // empty: every scan of the split
  std::string map = "connectivity"; // or train_trajectories
  std::filesystem::path glove;      // word vectors; empty: cache_dir / glove-6B-100d.bin
  // This host's caches (graphs, term indexes, lemmas, length priors, model replies).
  std::filesystem::path cache_dir = default_cache_dir();
  int threads = 0;                  // in-process worker threads; 0 = one per core
  MethodOptions method;
  BackendConfig landmarks, retrieval, grounding;
  BackendConfig rating{"none", {}};  // Approach II's path rater (method.ranking: rating)
  BackendConfig captioning{"none", {}};  // `travel caption`'s VLM; no run reads it
  ServicesConfig services;
};

// The data root a run reads: data_root with the observations overlay, if any.
DataRoot run_data_root(const Config& config);

// REVERIE's target is named by the annotators' object labels, so a run that read them would
// know where the target is: an embedded retrieval reads the objects' names only as an oracle.
void set_reverie_perception(Config& config, bool oracle_object_names);

// Throws travel::Error naming the file and key at fault.
Config load_config(const std::filesystem::path& file);
Config parse_config(const std::string& yaml_text, const std::filesystem::path& source);

// `configs/local.yaml` from the current directory, else from the source tree this binary was
// built from, so defaults work wherever the user stands.
std::filesystem::path resolve_project_file(const std::filesystem::path& relative);

}  // namespace travel
