#include "common/backends/vlm_path_rater.hpp"

#include "common/model_client/json_reply.hpp"
#include "common/model_client/model_errors.hpp"

namespace travel {

namespace {

constexpr const char* kSystemPrompt =
    "You judge whether a walk through a house, shown as the panoramas of the places it visits, follows a "
    "navigation instruction.";
constexpr const char* kCorrection =
    "That was not a rating. Answer with only the JSON object {\"rating\": n}, n an integer from 1 to 5.";

}  // namespace

VlmPathRater::VlmPathRater(std::shared_ptr<const model::ModelEndpoint> endpoint, model::PanoramaImages images)
    : endpoint_(std::move(endpoint)), images_(std::move(images)) {}

model::Conversation VlmPathRater::prompt(const std::string& instruction, const std::vector<std::string>& landmarks,
                                         std::vector<std::vector<std::string>> node_jpegs) {
  model::ChatMessage user{"user", {}};
  for (size_t n = 0; n < node_jpegs.size(); ++n) {
    user.content.push_back(model::ContentPart::text("Place " + std::to_string(n + 1) + " of the walk:"));
    for (auto& jpeg : node_jpegs[n]) user.content.push_back(model::ContentPart::jpeg(std::move(jpeg)));
  }
  std::string landmark_list;
  for (size_t i = 0; i < landmarks.size(); ++i) landmark_list += (i ? ", " : "") + landmarks[i];
  user.content.push_back(model::ContentPart::text(
      "Instruction: " + instruction + "\nLandmarks it mentions, in order: " + landmark_list +
      "\nHow well does this walk of " + std::to_string(node_jpegs.size()) +
      " places follow the instruction, from 1 (not at all) to 5 (exactly)? "
      "Answer with only a JSON object {\"rating\": n}."));
  return {{"system", {model::ContentPart::text(kSystemPrompt)}}, std::move(user)};
}

std::optional<double> VlmPathRater::parse_reply(const std::string& reply) {
  auto value = model::parse_json_reply(reply);
  if (!value) return std::nullopt;
  if (value->is_object()) {
    if (value->size() != 1 || !value->contains("rating")) return std::nullopt;
    value = (*value)["rating"];
  }
  if (!value->is_number_integer()) return std::nullopt;
  // Read at full width: get<int>() would wrap 4294967299 around to 3.
  const int64_t rating = value->is_number_unsigned() && value->get<uint64_t>() > 5 ? 0 : value->get<int64_t>();
  if (rating < 1 || rating > 5) return std::nullopt;
  return static_cast<double>(rating);
}

double VlmPathRater::rate(const Scene& scene, const std::string& instruction, const std::vector<std::string>& landmarks,
                          const Path& path) const {
  std::vector<std::vector<std::string>> node_jpegs;
  for (const auto& node : path) node_jpegs.push_back(images_.jpegs(scene.scan(), node));
  const auto accept = [](const std::string& reply) { return parse_reply(reply).has_value(); };
  std::string problem;
  if (const auto reply = endpoint_->ask(prompt(instruction, landmarks, std::move(node_jpegs)), accept, kCorrection, problem))
    return *parse_reply(*reply);
  throw model::MalformedReply("vlm path rating of the path to " + (path.empty() ? std::string("(empty)") : path.back()) +
                              " in scan " + scene.scan() + ": two malformed replies, the last " + problem);
}

}  // namespace travel
