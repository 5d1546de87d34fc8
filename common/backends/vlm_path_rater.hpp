#pragma once
// Approach II by a vision-language model: one chat request per hypothesis carries the
// panorama image(s) of its nodes in walking order, the instruction and the landmarks, and
// asks for a rating from 1 to 5 as JSON ({"rating": 4}). A malformed reply is asked for once
// more, then the episode fails naming the path's goal.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/model_client/model_endpoint.hpp"
#include "common/model_client/panorama_images.hpp"
#include "common/backends/path_rater.hpp"

namespace travel {

class VlmPathRater : public PathRater {
 public:
  VlmPathRater(std::shared_ptr<const model::ModelEndpoint> endpoint, model::PanoramaImages images);

  double rate(const Scene& scene, const std::string& instruction, const std::vector<std::string>& landmarks,
              const Path& path) const override;

  // {"rating": n} or a bare n, n an integer 1-5; nullopt for anything else.
  static std::optional<double> parse_reply(const std::string& reply);
  static model::Conversation prompt(const std::string& instruction, const std::vector<std::string>& landmarks,
                                    std::vector<std::vector<std::string>> node_jpegs);

 private:
  std::shared_ptr<const model::ModelEndpoint> endpoint_;
  model::PanoramaImages images_;
};

}  // namespace travel
