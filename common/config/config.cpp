#include "common/config/config.hpp"

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "common/core/error.hpp"
#include "common/env/task.hpp"

namespace travel {

namespace {

std::filesystem::path expand_home(const std::string& text) {
  if (text.rfind("~/", 0) == 0) {
    const char* home = std::getenv("HOME");
    return std::filesystem::path(home ? home : "") / text.substr(2);
  }
  return text;
}

class Reader {
 public:
  Reader(const std::filesystem::path& source) : source_(source.empty() ? "<config>" : source.string()) {}

  void check_keys(const YAML::Node& node, const std::string& path, const std::set<std::string>& allowed) const {
    if (!node) return;
    if (!node.IsMap()) fail(path, "must be a mapping");
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) fail(path, "has a key that is not a name (a list or mapping as a key)");
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) fail(path.empty() ? key : path + "." + key, "is not a known setting");
    }
  }

  template <typename T>
  void read(const YAML::Node& node, const std::string& key, const std::string& path, T& out) const {
    if (!node || !node[key]) return;
    try {
      out = node[key].as<T>();
    } catch (const YAML::Exception& e) {
      fail(path.empty() ? key : path + "." + key, "has the wrong type (" + std::string(e.what()) + ")");
    }
  }

  // A file or directory, "~/" expanded.
  void read_path(const YAML::Node& node, const std::string& key, const std::string& path,
                 std::filesystem::path& out) const {
    if (!node || !node[key]) return;
    std::string text;
    read(node, key, path, text);
    out = expand_home(text);
  }

  // A named choice: `parse` turns its text into the value or throws travel::Error saying why.
  template <typename T, typename Parse>
  void read_choice(const YAML::Node& node, const std::string& key, const std::string& path, Parse parse,
                   T& out) const {
    if (!node || !node[key]) return;
    std::string text;
    read(node, key, path, text);
    try {
      out = parse(text);
    } catch (const Error& e) {
      fail(path + "." + key, e.what());
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw Error(source_ + ": '" + key + "' " + what);
  }

 private:
  std::string source_;
};

BackendConfig read_backend(const Reader& reader, const YAML::Node& node, const std::string& path) {
  BackendConfig b;
  if (!node) return b;
  if (!node.IsMap()) reader.fail(path, "must be a mapping with at least 'kind'");
  reader.read(node, "kind", path, b.kind);
  b.options = YAML::Clone(node);
  b.options.remove("kind");
  return b;
}

}  // namespace

std::filesystem::path resolve_project_file(const std::filesystem::path& relative) {
  if (relative.is_absolute() || std::filesystem::exists(relative)) return relative;
  const auto in_source = std::filesystem::path(TRAVEL_SOURCE_DIR) / relative;
  return std::filesystem::exists(in_source) ? in_source : relative;
}

DataRoot run_data_root(const Config& config) { return DataRoot(config.data_root, config.observations); }

void set_reverie_perception(Config& config, bool oracle_object_names) {
  if (config.retrieval.kind != "embedded") return;
  if (!config.retrieval.options || !config.retrieval.options.IsMap())
    config.retrieval.options = YAML::Node(YAML::NodeType::Map);
  config.retrieval.options["use_objects"] = oracle_object_names;
}

Config parse_config(const std::string& yaml_text, const std::filesystem::path& source) {
  Config c;
  c.source = source;
  Reader reader(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw Error((source.empty() ? std::string("<config>") : source.string()) + ": malformed YAML (" + e.what() + ")");
  }
  if (!root || root.IsNull()) return c;
  reader.check_keys(root, "", {"data_root", "observations", "split", "scans", "map", "glove", "cache_dir", "threads", "method", "backends", "services"});
  reader.read_path(root, "data_root", "", c.data_root);
  reader.read_path(root, "observations", "", c.observations);
  reader.read(root, "split", "", c.split);
  reader.read(root, "scans", "", c.scans);
  reader.read(root, "map", "", c.map);
  reader.read_path(root, "glove", "", c.glove);
  reader.read_path(root, "cache_dir", "", c.cache_dir);
  reader.read(root, "threads", "", c.threads);

  const YAML::Node method = root["method"];
  reader.check_keys(method, "method", {"top_k", "repeats", "seed", "success_ndtw", "ranking", "hypotheses", "routes",
                                       "max_hops", "keep_hypotheses", "waypoints", "weights", "lazy_grounding",
                                       "lazy_round_nodes", "length_prior_from", "rerank"});
  reader.read(method, "top_k", "method", c.method.top_k);
  reader.read(method, "repeats", "method", c.method.repeats);
  reader.read(method, "seed", "method", c.method.seed);
  reader.read(method, "success_ndtw", "method", c.method.success_ndtw);
  reader.read_choice(method, "ranking", "method", parse_ranking, c.method.ranking);
  reader.read_choice(method, "hypotheses", "method", parse_hypothesis_mode, c.method.hypotheses);
  reader.read_choice(method, "routes", "method", parse_routes, c.method.routes);
  reader.read(method, "max_hops", "method", c.method.max_hops);
  reader.read(method, "keep_hypotheses", "method", c.method.keep_hypotheses);
  reader.read(method, "waypoints", "method", c.method.waypoints);
  reader.read(method, "lazy_grounding", "method", c.method.lazy_grounding);
  reader.read(method, "lazy_round_nodes", "method", c.method.lazy_round_nodes);
  reader.read_choice(method, "length_prior_from", "method", parse_task, c.method.length_prior_from);
  if (method) {
    const YAML::Node weights = method["weights"];
    std::set<std::string> names = {"goal_room", "goal_object"};
    for (std::string_view name : kRankingTermNames) names.emplace(name);
    reader.check_keys(weights, "method.weights", names);
    auto& w = c.method.weights;
    for (size_t t = 0; t < kRankingTermCount; ++t)
      reader.read(weights, std::string(kRankingTermNames[t]), "method.weights", w.terms[t]);
    reader.read(weights, "goal_room", "method.weights", w.goal_room);
    reader.read(weights, "goal_object", "method.weights", w.goal_object);
    const YAML::Node rerank = method["rerank"];
    reader.check_keys(rerank, "method.rerank", {"top", "mean", "scale", "hidden", "bias", "output", "linear"});
    Reranker& r = c.method.rerank;
    reader.read(rerank, "top", "method.rerank", r.top);
    reader.read(rerank, "mean", "method.rerank", r.mean);
    reader.read(rerank, "scale", "method.rerank", r.scale);
    reader.read(rerank, "hidden", "method.rerank", r.hidden);
    reader.read(rerank, "bias", "method.rerank", r.bias);
    reader.read(rerank, "output", "method.rerank", r.output);
    reader.read(rerank, "linear", "method.rerank", r.linear);
  }
  if (c.method.max_hops < 1) reader.fail("method.max_hops", "must be at least 1");
  if (c.method.keep_hypotheses < 1) reader.fail("method.keep_hypotheses", "must be at least 1");
  if (c.method.waypoints < 0) reader.fail("method.waypoints", "must be at least 0");
  if (c.method.waypoints > 0 && c.method.hypotheses != HypothesisMode::kAllNodes)
    reader.fail("method.waypoints", "chains hypotheses of hypotheses: all_nodes only");
  if (c.method.top_k < 1) reader.fail("method.top_k", "must be at least 1");
  if (c.method.lazy_round_nodes < 1) reader.fail("method.lazy_round_nodes", "must be at least 1");
  if (c.method.repeats < 1) reader.fail("method.repeats", "must be at least 1");
  if (c.method.rerank.top < 0) reader.fail("method.rerank.top", "must be at least 0 (0: no reranking)");
  if (const std::string wrong = c.method.rerank.shape_error(); c.method.rerank.active() && !wrong.empty())
    reader.fail("method.rerank", wrong);

  const YAML::Node backends = root["backends"];
  reader.check_keys(backends, "backends", {"landmarks", "retrieval", "grounding", "rating", "captioning"});
  if (backends) {
    c.landmarks = read_backend(reader, backends["landmarks"], "backends.landmarks");
    c.retrieval = read_backend(reader, backends["retrieval"], "backends.retrieval");
    c.grounding = read_backend(reader, backends["grounding"], "backends.grounding");
    if (backends["rating"]) c.rating = read_backend(reader, backends["rating"], "backends.rating");
    if (backends["captioning"]) c.captioning = read_backend(reader, backends["captioning"], "backends.captioning");
  }

  const YAML::Node services = root["services"];
  reader.check_keys(services, "services", {"broker", "coordinator", "evaluator", "workers", "heartbeat_ms", "liveness",
                                           "request_timeout_ms", "request_retries", "request_deadline_ms", "window", "grounding_batch_nodes", "worker_batch", "log_dir",
                                           "security", "journal_dir"});
  auto& s = c.services;
  reader.read(services, "broker", "services", s.broker);
  reader.read(services, "coordinator", "services", s.coordinator);
  reader.read(services, "evaluator", "services", s.evaluator);
  if (services && services["workers"]) {
    reader.check_keys(services["workers"], "services.workers", {kStageServices.begin(), kStageServices.end()});
    for (auto& [name, count] : s.workers) reader.read(services["workers"], name, "services.workers", count);
  }
  reader.read(services, "heartbeat_ms", "services", s.heartbeat_ms);
  reader.read(services, "liveness", "services", s.liveness);
  reader.read(services, "request_timeout_ms", "services", s.request_timeout_ms);
  reader.read(services, "request_retries", "services", s.request_retries);
  reader.read(services, "request_deadline_ms", "services", s.request_deadline_ms);
  if (s.request_timeout_ms < 1) reader.fail("services.request_timeout_ms", "must be at least 1");
  if (s.request_retries < 0) reader.fail("services.request_retries", "must not be negative");
  if (s.request_deadline_ms < 0) reader.fail("services.request_deadline_ms", "must not be negative (0: no deadline)");
  reader.read(services, "window", "services", s.window);
  reader.read(services, "grounding_batch_nodes", "services", s.grounding_batch_nodes);
  reader.read(services, "worker_batch", "services", s.worker_batch);
  if (s.worker_batch < 1 || s.worker_batch > 1024) reader.fail("services.worker_batch", "must be between 1 and 1024");
  reader.read(services, "log_dir", "services", s.log_dir);
  reader.read(services, "journal_dir", "services", s.journal_dir);
  if (!s.journal_dir.empty()) s.journal_dir = expand_home(s.journal_dir).string();
  if (services && services["security"]) {
    const YAML::Node security = services["security"];
    reader.check_keys(security, "services.security", {"secret_key", "server_public_key", "allow_list"});
    reader.read_path(security, "secret_key", "services.security", s.security.secret_key);
    reader.read_path(security, "server_public_key", "services.security", s.security.server_public_key);
    reader.read_path(security, "allow_list", "services.security", s.security.allow_list);
  }
  return c;
}

Config load_config(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error("could not open config " + file.string() + ": is the path valid?");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_config(buffer.str(), file);
}

}  // namespace travel
