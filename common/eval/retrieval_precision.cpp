#include "common/eval/retrieval_precision.hpp"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/core/error.hpp"
#include "common/metrics/path_metrics.hpp"
#include "common/pipeline/planning.hpp"

namespace travel {

namespace {

std::set<std::string> words_of(std::string text) {
  for (char& c : text) c = (c == '#' || c == '_' || c == '-') ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::istringstream in(text);
  std::set<std::string> words;
  for (std::string w; in >> w;) words.insert(w);
  return words;
}

std::string last_word(const std::string& landmark) {
  std::istringstream in(landmark);
  std::string word, last;
  while (in >> word) last = word;
  for (char& c : last) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return last;
}

// (near the goal, by name) of the top nodes, each over k: a map with fewer than k nodes
// cannot score full marks.
std::pair<double, double> precision_of(const NavGraph& graph, const ObservationStore& objects,
                                       const RetrievalQuery& query, const std::vector<ViewpointId>& top, int k) {
  if (top.empty() || k <= 0) return {0.0, 0.0};
  const std::string head = last_word(query.landmark);
  int near = 0, named = 0;
  for (const auto& node : top) {
    bool close = false;
    for (const auto& goal : query.goals) close = close || graph.distance(node, goal) < metrics::kSuccessDistance;
    near += close;
    bool has_name = false;
    if (const NodeObservation* obs = objects.find(node))
      for (const auto& object : obs->objects) has_name = has_name || words_of(object.name).count(head) > 0;
    named += has_name;
  }
  return {static_cast<double>(near) / k, static_cast<double>(named) / k};
}

}  // namespace

std::map<std::pair<std::string, std::string>, RetrievalQuery> retrieval_queries(const std::filesystem::path& episodes_jsonl) {
  std::ifstream in(episodes_jsonl);
  if (!in) throw Error("could not open " + episodes_jsonl.string());
  std::map<std::pair<std::string, std::string>, RetrievalQuery> queries;
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    nlohmann::json e;
    try {
      e = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& error) {
      throw Error(episodes_jsonl.string() + ":" + std::to_string(line_number) + ": not JSON (" + error.what() + ")");
    }
    const auto landmarks = e.value("landmarks", nlohmann::json::array());
    const auto reference = e.value("reference", nlohmann::json::array());
    if (!landmarks.is_array() || landmarks.empty() || !reference.is_array() || reference.empty()) continue;
    const std::string scan = e.value("scan", "");
    auto& query = queries[{scan, landmarks.back().get<std::string>()}];
    query.scan = scan;
    query.landmark = landmarks.back().get<std::string>();
    query.goals.insert(reference.back().get<std::string>());
  }
  return queries;
}

std::pair<double, double> precision_at_k(const Scene& scene, const Retriever& retriever, const RetrievalQuery& query,
                                         int k) {
  std::vector<ViewpointId> top;
  for (auto& node : retriever.retrieve(scene, {query.landmark}, k)) top.push_back(std::move(node.id));
  return precision_of(scene.full_graph(), scene.observations(), query, top, k);
}

RetrievalPrecision precision_of_results(const World& world, const std::vector<EpisodeResult>& results) {
  std::map<std::pair<std::string, std::string>, RetrievalQuery> queries;
  std::map<std::pair<std::string, std::string>, const std::vector<ViewpointId>*> tops;
  for (const auto& r : results) {
    if (r.landmarks.empty() || !r.episode.has_reference || r.retrieved_last.empty()) continue;
    const std::pair<std::string, std::string> key{r.episode.scan, r.landmarks.back()};
    auto& query = queries[key];
    query.scan = key.first;
    query.landmark = key.second;
    query.goals.insert(r.episode.reference.back());
    tops.emplace(key, &r.retrieved_last);
  }
  RetrievalPrecision mean;
  std::string loaded_scan;
  ObservationStore objects;
  for (const auto& [key, query] : queries) {  // by scan, so each scan's objects are read once
    if (key.first != loaded_scan) {
      objects = ObservationStore::load({}, world.data_root().objects(key.first));
      loaded_scan = key.first;
    }
    const auto [near, named] =
        precision_of(world.scene(key.first)->full_graph(), objects, query, *tops.at(key), kRetrievedLast);
    mean.near_goal += near;
    mean.by_name += named;
    ++mean.pairs;
  }
  if (mean.pairs > 0) mean.near_goal /= mean.pairs, mean.by_name /= mean.pairs;
  return mean;
}


RetrievalPrecision mean_precision_at_k(const World& world, const Retriever& retriever,
                                       const std::map<std::pair<std::string, std::string>, RetrievalQuery>& queries,
                                       int k) {
  RetrievalPrecision mean;
  for (const auto& [key, query] : queries) {
    const auto [near, named] = precision_at_k(*world.scene(query.scan), retriever, query, k);
    mean.near_goal += near;
    mean.by_name += named;
    ++mean.pairs;
  }
  if (mean.pairs > 0) mean.near_goal /= mean.pairs, mean.by_name /= mean.pairs;
  return mean;
}

}  // namespace travel
