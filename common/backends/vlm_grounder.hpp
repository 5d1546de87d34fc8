#pragma once
// Step 4 by a vision-language model (the paper's Approach I, GPT-4o): one chat request per
// node carries the node's panorama image(s) and every landmark, and asks for a JSON array of
// "yes"/"no", one per landmark in order; the answers become the node's column of the binary
// matrix. Nodes are asked concurrently (the endpoint's max_concurrency bounds the requests in
// flight). A malformed reply is asked for once more, then the episode fails naming the node.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/model_client/model_endpoint.hpp"
#include "common/model_client/panorama_images.hpp"
#include "common/backends/backends.hpp"

namespace travel {

class VlmGrounder : public Grounder {
 public:
  VlmGrounder(std::shared_ptr<const model::ModelEndpoint> endpoint, model::PanoramaImages images);

  // Throws travel::Error naming a missing image file, model::ServerError, or
  // model::MalformedReply naming the node.
  GroundingMatrix ground(const Scene& scene, const std::vector<std::string>& landmarks,
                         const std::vector<ViewpointId>& nodes) const override;

  // One 0/1 per landmark: a JSON array of `count` entries, each "yes"/"no" (any case) or a
  // boolean; nullopt for anything else.
  static std::optional<std::vector<double>> parse_reply(const std::string& reply, size_t count);
  static model::Conversation prompt(const std::vector<std::string>& landmarks, std::vector<std::string> jpegs);

 private:
  std::vector<double> ground_node(const Scene& scene, const std::vector<std::string>& landmarks,
                                  const ViewpointId& node) const;

  std::shared_ptr<const model::ModelEndpoint> endpoint_;
  model::PanoramaImages images_;
};

}  // namespace travel
