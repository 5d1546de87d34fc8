#include "common/backends/embedding_retriever.hpp"

#include <algorithm>
#include <numeric>

#include "common/core/error.hpp"

namespace travel {

EmbeddingRetriever::EmbeddingRetriever(EmbeddingRetrieverOptions options,
                                       std::shared_ptr<const model::ModelEndpoint> endpoint)
    : options_(std::move(options)), endpoint_(std::move(endpoint)) {
  if (!options_.text_embeddings.empty()) text_table_ = model::EmbeddingTable::load(options_.text_embeddings);
  if (!text_table_ && !endpoint_)
    throw Error("embedding retrieval needs text embeddings: a text_embeddings file or an embeddings server (base_url)");
}

std::string EmbeddingRetriever::query_text(const std::string& landmark) const {
  std::string text = options_.text_template;
  const std::string placeholder = "{landmark}";
  for (auto at = text.find(placeholder); at != std::string::npos; at = text.find(placeholder, at + landmark.size()))
    text.replace(at, placeholder.size(), landmark);
  return text;
}

std::shared_ptr<const model::EmbeddingTable> EmbeddingRetriever::node_table(const std::string& scan) const {
  {
    std::lock_guard lock(mutex_);
    if (auto it = node_tables_.find(scan); it != node_tables_.end()) return it->second;
  }
  // Loaded outside the lock: two threads may both read a scan once, never block each other.
  auto table = std::make_shared<const model::EmbeddingTable>(
      model::EmbeddingTable::load(options_.node_embeddings / (scan + ".npy")));
  std::lock_guard lock(mutex_);
  return node_tables_.emplace(scan, std::move(table)).first->second;
}

Eigen::VectorXf EmbeddingRetriever::text_embedding(const std::string& text) const {
  if (text_table_) {
    if (const int row = text_table_->row_of(text); row >= 0) return text_table_->rows().row(row).transpose();
    if (!endpoint_)
      throw Error("landmark text '" + text + "' is not in " + model::EmbeddingTable::ids_file(text_table_->file()).string() +
                  " and no embeddings server is configured");
  }
  const std::vector<float> values = endpoint_->embed(text);
  Eigen::VectorXf v = Eigen::Map<const Eigen::VectorXf>(values.data(), static_cast<Eigen::Index>(values.size()));
  const float norm = v.norm();
  if (!(norm > 0)) throw Error("the embeddings server returned an all-zero embedding for '" + text + "'");
  return v / norm;
}

std::vector<ScoredNode> EmbeddingRetriever::retrieve(const Scene& scene, const std::vector<std::string>& landmarks,
                                                     int k) const {
  if (landmarks.empty() || k <= 0) return {};
  const auto table = node_table(scene.scan());
  const Eigen::VectorXf text = text_embedding(query_text(landmarks.back()));
  if (text.size() != table->dimension())
    throw Error("the text embedding has " + std::to_string(text.size()) + " dimensions but " + table->file().string() +
                " has " + std::to_string(table->dimension()));
  const NavGraph& map = scene.planning_map();
  std::vector<double> scores(map.size());
  for (int i = 0; i < map.size(); ++i) {
    const int row = table->row_of(map.id(i));
    if (row < 0)
      throw Error("viewpoint " + map.id(i) + " of scan " + scene.scan() + " has no embedding in " +
                  model::EmbeddingTable::ids_file(table->file()).string());
    scores[i] = table->rows().row(row).dot(text);
  }
  std::vector<int> order(map.size());
  std::iota(order.begin(), order.end(), 0);
  const size_t keep = std::min<size_t>(k, order.size());
  std::partial_sort(order.begin(), order.begin() + keep, order.end(),
                    [&](int a, int b) { return scores[a] != scores[b] ? scores[a] > scores[b] : a < b; });
  std::vector<ScoredNode> out;
  for (size_t r = 0; r < keep; ++r) out.push_back({map.id(order[r]), scores[order[r]]});
  return out;
}

}  // namespace travel
