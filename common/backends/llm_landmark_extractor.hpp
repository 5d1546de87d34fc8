#pragma once
// Step 1 by a language model (the paper: Llama-3.1-8B-Instruct): the instruction goes to a
// chat server with a prompt asking for the ordered landmark phrases as a JSON array of
// strings. A reply that is not exactly that is asked for once more; if the second reply is
// malformed too, the embedded extractor answers and the fallback is counted.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/model_client/model_endpoint.hpp"
#include "common/backends/backends.hpp"

namespace travel {

class LlmLandmarkExtractor : public LandmarkExtractor {
 public:
  LlmLandmarkExtractor(std::shared_ptr<const model::ModelEndpoint> endpoint,
                       std::shared_ptr<const LandmarkExtractor> fallback);

  // Throws model::ServerError when the server cannot be reached after its retries.
  std::vector<std::string> extract(const std::string& instruction) const override;

  // The landmarks of a reply: a JSON array of non-empty strings (optionally in a code fence);
  // nullopt for anything else.
  static std::optional<std::vector<std::string>> parse_reply(const std::string& reply);
  static model::Conversation prompt(const std::string& instruction);

 private:
  std::shared_ptr<const model::ModelEndpoint> endpoint_;
  std::shared_ptr<const LandmarkExtractor> fallback_;
};

}  // namespace travel
