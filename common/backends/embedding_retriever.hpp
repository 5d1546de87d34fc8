#pragma once
// Step 2 as the paper does it (SigLIP): the cosine similarity between the last landmark's
// text embedding and every planning-map node's panorama embedding; best first, ties by
// ascending planning-map index.
//   Node embeddings: <node_embeddings>/<scan>.npy (float32 [N, D]) and <scan>.ids.txt (N
//   viewpoint ids, one a line), loaded once per scan; see embedding_table.hpp and
//   tools/siglip_embeddings/make_siglip_embeddings.py.
//   Text embeddings: a precomputed table (<file>.npy + <file>.ids.txt, one landmark text a
//   line) and/or an embeddings server (POST /embeddings); the table is looked up first.
// The text embedded is text_template with "{landmark}" replaced by the landmark.
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "common/model_client/embedding_table.hpp"
#include "common/model_client/model_endpoint.hpp"
#include "common/backends/backends.hpp"

namespace travel {

struct EmbeddingRetrieverOptions {
  std::filesystem::path node_embeddings;  // directory of <scan>.npy + <scan>.ids.txt
  std::filesystem::path text_embeddings;  // optional precomputed table (.npy)
  std::string text_template = "{landmark}";
};

class EmbeddingRetriever : public Retriever {
 public:
  // `endpoint` may be null when every landmark text is in the precomputed table.
  EmbeddingRetriever(EmbeddingRetrieverOptions options, std::shared_ptr<const model::ModelEndpoint> endpoint);

  // Throws travel::Error naming the file when a scan's embeddings are missing or lack a
  // planning-map viewpoint, when a text has no embedding, or when dimensions differ.
  std::vector<ScoredNode> retrieve(const Scene& scene, const std::vector<std::string>& landmarks,
                                   int k) const override;

  std::string query_text(const std::string& landmark) const;

 private:
  std::shared_ptr<const model::EmbeddingTable> node_table(const std::string& scan) const;
  Eigen::VectorXf text_embedding(const std::string& text) const;

  EmbeddingRetrieverOptions options_;
  std::shared_ptr<const model::ModelEndpoint> endpoint_;
  std::optional<model::EmbeddingTable> text_table_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::shared_ptr<const model::EmbeddingTable>> node_tables_;
};

}  // namespace travel
