#include "common/pipeline/run_options.hpp"

#include <charconv>
#include <set>
#include <vector>

#include "common/core/stable_hash.hpp"
#include "common/backends/backend_factory.hpp"
#include "common/env/task.hpp"

namespace travel {

namespace {

// Where a host reaches its model and keeps its files: may differ between hosts of one run.
const std::set<std::string> kDeploymentKeys = {
    "base_url",        "api_key_env", "timeout_s", "unreachable_timeout_s", "max_concurrency", "retries",
    "backoff_initial_ms", "backoff_max_ms", "retry_after_max_s", "cache", "image_root", "node_embeddings",
    "text_embeddings", "keep_alive", "pricing"};

std::string number_text(double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

std::string bool_text(bool value) { return value ? "true" : "false"; }

// One spelling per value: 0.60 and 0.6 are one number, yes and true one boolean.
std::string scalar_text(const std::string& text) {
  double number = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), number);
  if (ec == std::errc() && end == text.data() + text.size() && !text.empty()) return number_text(number);
  bool flag = false;
  if (YAML::convert<bool>::decode(YAML::Node(text), flag)) return bool_text(flag);
  return text;
}

void flatten(const YAML::Node& node, const std::string& prefix, OptionEntries& out) {
  if (!node || node.IsNull()) return;
  if (node.IsScalar()) {
    out[prefix] = scalar_text(node.Scalar());
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) flatten(node[i], prefix + "." + std::to_string(i), out);
  } else if (node.IsMap()) {
    for (const auto& kv : node) flatten(kv.second, prefix + "." + kv.first.as<std::string>(), out);
  }
}

// `text`: what the embedded backends run with (read as the factory reads it).
void add_backend(const BackendConfig& backend, const std::string& stage, const EmbeddedTextOptions& text,
                 OptionEntries& out) {
  const std::string prefix = "backends." + stage;
  out[prefix + ".kind"] = backend.kind;
  if (backend.kind != "embedded") {
    if (!backend.options || !backend.options.IsMap()) return;
    for (const auto& kv : backend.options) {
      const std::string key = kv.first.as<std::string>();
      if (!kDeploymentKeys.count(key)) flatten(kv.second, prefix + "." + key, out);
    }
    return;
  }
  if (stage == "grounding") {
    out[prefix + ".threshold"] = number_text(text.threshold);
    out[prefix + ".graded"] = bool_text(text.graded);
    out[prefix + ".graded_floor"] = number_text(text.graded_floor);
  } else if (stage == "retrieval") {
    out[prefix + ".support_weight"] = number_text(text.support_weight);
    out[prefix + ".use_captions"] = bool_text(text.use_captions);
    out[prefix + ".use_objects"] = bool_text(text.use_objects);
  }
}

// Only when set, so that the digest of a run without the prior or the anchor stays what it was.
void add_pointer(const Config& config, OptionEntries& out) {
  const PointerOptions pointer = pointer_options(config);
  if (pointer.anchor_weight != 0) out["backends.retrieval.pointer_anchor_weight"] = number_text(pointer.anchor_weight);
  if (!pointer.prior) return;
  out["backends.retrieval.pointer_prior_from"] = "reverie";
  out["backends.retrieval.pointer_prior_weight"] = number_text(pointer.prior_weight);
}

bool starts_with(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

}  // namespace

OptionEntries run_options(const Config& config) {
  OptionEntries out;
  out["map"] = config.map;
  const MethodOptions& m = config.method;
  out["method.top_k"] = std::to_string(m.top_k);
  out["method.repeats"] = std::to_string(m.repeats);
  out["method.seed"] = std::to_string(m.seed);
  out["method.success_ndtw"] = number_text(m.success_ndtw);
  out["method.ranking"] = to_string(m.ranking);
  out["method.hypotheses"] = to_string(m.hypotheses);
  out["method.routes"] = to_string(m.routes);
  out["method.max_hops"] = std::to_string(m.max_hops);
  out["method.keep_hypotheses"] = std::to_string(m.keep_hypotheses);
  // Only when set, so that the digest of a run without waypoints stays what it was.
  if (m.waypoints != 0) out["method.waypoints"] = std::to_string(m.waypoints);
  out["method.lazy_grounding"] = bool_text(m.lazy_grounding);
  out["method.lazy_round_nodes"] = std::to_string(m.lazy_round_nodes);
  // Only when not R2R's, so that the digest of every earlier run stays what it was.
  if (m.length_prior_from != Task::kR2R) out["method.length_prior_from"] = to_string(m.length_prior_from);
  for (size_t t = 0; t < kRankingTermCount; ++t)
    out["method.weights." + std::string(kRankingTermNames[t])] = number_text(m.weights.terms[t]);
  out["method.weights.goal_room"] = number_text(m.weights.goal_room);
  // Only when set, so that the digest of every earlier run stays what it was.
  if (m.weights.goal_object != 0) out["method.weights.goal_object"] = number_text(m.weights.goal_object);
  if (m.reranking()) {  // only where it chooses, so that the digest of every other run stays
    out["method.rerank.top"] = std::to_string(m.rerank.top);
    std::string numbers;
    const auto add = [&](const std::vector<double>& v) {
      for (double x : v) numbers += (numbers.empty() ? "" : " ") + number_text(x);
    };
    for (const auto* v : {&m.rerank.mean, &m.rerank.scale, &m.rerank.linear, &m.rerank.bias, &m.rerank.output}) add(*v);
    for (const auto& row : m.rerank.hidden) add(row);
    out["method.rerank.weights"] = numbers;
  }
  const EmbeddedTextOptions text = embedded_text_options(config);
  add_backend(config.landmarks, "landmarks", text, out);
  add_backend(config.retrieval, "retrieval", text, out);
  add_pointer(config, out);
  add_backend(config.grounding, "grounding", text, out);
  add_backend(config.rating, "rating", text, out);
  return out;
}

OptionEntries stage_options(const OptionEntries& run, const std::string& stage) {
  // What each stage's handler reads; the coordinator reads the rest of `method` itself.
  static const std::map<std::string, std::vector<std::string>> kRead = {
      {"landmarks", {"backends.landmarks."}},
      // The embedded retriever counts support at the embedded grounding's threshold.
      {"retrieval", {"map", "backends.retrieval.", "backends.grounding.kind", "backends.grounding.threshold"}},
      {"paths", {"map", "method.hypotheses", "method.routes", "method.max_hops"}},
      {"grounding", {"backends.grounding."}},
      {"alignment",
       {"method.ranking", "method.weights.", "method.rerank.", "method.hypotheses", "method.keep_hypotheses",
        "method.length_prior_from"}},
      {"rating", {"backends.rating."}},
      {"evaluator", {"map", "method.repeats", "method.success_ndtw"}},
  };
  OptionEntries out;
  const auto read = kRead.find(stage);
  if (read == kRead.end()) return out;
  for (const auto& [key, value] : run)
    for (const auto& prefix : read->second)
      if (prefix.back() == '.' ? starts_with(key, prefix) : key == prefix) out[key] = value;
  return out;
}

std::string options_digest(const OptionEntries& entries) {
  std::vector<std::string> lines;
  for (const auto& [key, value] : entries) lines.push_back(key + "=" + value);
  std::vector<std::string_view> parts{"run options 1"};
  parts.insert(parts.end(), lines.begin(), lines.end());
  return fast_content_hash(parts);
}

nlohmann::json options_summary_fields(const OptionEntries& run) {
  nlohmann::json fields{{"options", run}, {"options_digest", options_digest(run)}};
  const auto text = [&run](const char* key) {
    const auto it = run.find(key);
    return it == run.end() ? std::string() : it->second;
  };
  fields["map"] = text("map");
  fields["hypotheses"] = text("method.hypotheses");
  fields["ranking"] = text("method.ranking");
  try {
    fields["seed"] = std::stoull(text("method.seed"));
    fields["top_k"] = std::stoi(text("method.top_k"));
  } catch (const std::exception&) {  // not numbers: an options map from elsewhere; the entries say it
  }
  return fields;
}

nlohmann::json run_summary_fields(const Config& config) {
  nlohmann::json fields = options_summary_fields(run_options(config));
  fields["data_root"] = std::filesystem::absolute(config.data_root).string();
  return fields;
}

std::string describe_differences(const OptionEntries& here, const OptionEntries& run) {
  std::set<std::string> keys;
  for (const auto& [key, value] : here) keys.insert(key);
  for (const auto& [key, value] : run) keys.insert(key);
  std::string text;
  for (const auto& key : keys) {
    const auto mine = here.find(key), theirs = run.find(key);
    if (mine != here.end() && theirs != run.end() && mine->second == theirs->second) continue;
    text += (text.empty() ? "" : "; ") + key + " is " + (mine == here.end() ? "unset" : mine->second) + " here, " +
            (theirs == run.end() ? "unset" : theirs->second) + " in the run";
  }
  return text;
}

}  // namespace travel
