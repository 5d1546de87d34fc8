#include "common/backends/vlm_grounder.hpp"

#include <algorithm>
#include <cctype>

#include "common/model_client/json_reply.hpp"
#include "common/model_client/model_errors.hpp"
#include "common/model_client/parallel_for.hpp"

namespace travel {

namespace {

constexpr const char* kSystemPrompt = "You look at panoramas of places in a house and say what can be seen there.";
constexpr const char* kCorrection =
    "That was not a JSON array with one \"yes\" or \"no\" per landmark. Answer with only the JSON array.";

std::optional<double> parse_answer(const nlohmann::json& item) {
  if (item.is_boolean()) return item.get<bool>() ? 1.0 : 0.0;
  if (!item.is_string()) return std::nullopt;
  std::string word = item.get<std::string>();
  std::transform(word.begin(), word.end(), word.begin(), [](unsigned char c) { return std::tolower(c); });
  if (word == "yes") return 1.0;
  if (word == "no") return 0.0;
  return std::nullopt;
}

}  // namespace

VlmGrounder::VlmGrounder(std::shared_ptr<const model::ModelEndpoint> endpoint, model::PanoramaImages images)
    : endpoint_(std::move(endpoint)), images_(std::move(images)) {}

model::Conversation VlmGrounder::prompt(const std::vector<std::string>& landmarks, std::vector<std::string> jpegs) {
  std::string task = "The image" + std::string(jpegs.size() > 1 ? "s show" : " shows") +
                     " the panorama of one place. For each landmark below, is it visible in this place?\n";
  for (size_t i = 0; i < landmarks.size(); ++i) task += std::to_string(i + 1) + ". " + landmarks[i] + "\n";
  task += "Answer with only a JSON array of " + std::to_string(landmarks.size()) +
          " strings, \"yes\" or \"no\", one per landmark in this order.";
  model::ChatMessage user{"user", {}};
  for (auto& jpeg : jpegs) user.content.push_back(model::ContentPart::jpeg(std::move(jpeg)));
  user.content.push_back(model::ContentPart::text(task));
  return {{"system", {model::ContentPart::text(kSystemPrompt)}}, std::move(user)};
}

std::optional<std::vector<double>> VlmGrounder::parse_reply(const std::string& reply, size_t count) {
  const auto value = model::parse_json_reply(reply);
  if (!value || !value->is_array() || value->size() != count) return std::nullopt;
  std::vector<double> column;
  for (const auto& item : *value) {
    const auto answer = parse_answer(item);
    if (!answer) return std::nullopt;
    column.push_back(*answer);
  }
  return column;
}

std::vector<double> VlmGrounder::ground_node(const Scene& scene, const std::vector<std::string>& landmarks,
                                             const ViewpointId& node) const {
  const auto accept = [&](const std::string& reply) { return parse_reply(reply, landmarks.size()).has_value(); };
  std::string problem;
  if (const auto reply = endpoint_->ask(prompt(landmarks, images_.jpegs(scene.scan(), node)), accept, kCorrection, problem))
    return *parse_reply(*reply, landmarks.size());
  throw model::MalformedReply("vlm grounding of viewpoint " + node + " in scan " + scene.scan() +
                              ": two malformed replies, the last " + problem);
}

GroundingMatrix VlmGrounder::ground(const Scene& scene, const std::vector<std::string>& landmarks,
                                    const std::vector<ViewpointId>& nodes) const {
  GroundingMatrix matrix(landmarks.size(), std::vector<double>(nodes.size(), 0.0));
  if (landmarks.empty()) return matrix;
  model::parallel_for(nodes.size(), endpoint_->options().max_concurrency, [&](size_t j) {
    const std::vector<double> column = ground_node(scene, landmarks, nodes[j]);
    for (size_t i = 0; i < landmarks.size(); ++i) matrix[i][j] = column[i];
  });
  return matrix;
}

}  // namespace travel
