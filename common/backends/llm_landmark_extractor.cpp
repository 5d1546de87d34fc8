#include "common/backends/llm_landmark_extractor.hpp"

#include <spdlog/spdlog.h>

#include "common/model_client/json_reply.hpp"

namespace travel {

namespace {

constexpr const char* kSystemPrompt =
    "You read navigation instructions for a robot in a house and list the landmarks it passes.";

constexpr const char* kTask =
    "List the landmarks of this instruction in the order the robot reaches them: short noun phrases "
    "for places and objects (for example \"hallway\", \"kitchen bar\", \"bedroom door\"), without "
    "directions or verbs. The last landmark is where the robot stops.\n"
    "Answer with only a JSON array of strings, for example [\"hallway\", \"kitchen bar\"].\n\n"
    "Instruction: ";

constexpr const char* kCorrection = "That was not a JSON array of strings. Answer with only the JSON array.";

}  // namespace

LlmLandmarkExtractor::LlmLandmarkExtractor(std::shared_ptr<const model::ModelEndpoint> endpoint,
                                           std::shared_ptr<const LandmarkExtractor> fallback)
    : endpoint_(std::move(endpoint)), fallback_(std::move(fallback)) {}

model::Conversation LlmLandmarkExtractor::prompt(const std::string& instruction) {
  return {{"system", {model::ContentPart::text(kSystemPrompt)}},
          {"user", {model::ContentPart::text(kTask + instruction)}}};
}

std::optional<std::vector<std::string>> LlmLandmarkExtractor::parse_reply(const std::string& reply) {
  const auto value = model::parse_json_reply(reply);
  if (!value || !value->is_array() || value->empty()) return std::nullopt;
  std::vector<std::string> landmarks;
  for (const auto& item : *value) {
    if (!item.is_string()) return std::nullopt;
    std::string phrase = item.get<std::string>();
    const auto begin = phrase.find_first_not_of(" \t\n");
    if (begin == std::string::npos) return std::nullopt;
    landmarks.push_back(phrase.substr(begin, phrase.find_last_not_of(" \t\n") - begin + 1));
  }
  return landmarks;
}

std::vector<std::string> LlmLandmarkExtractor::extract(const std::string& instruction) const {
  const auto accept = [](const std::string& reply) { return parse_reply(reply).has_value(); };
  std::string problem;
  if (const auto reply = endpoint_->ask(prompt(instruction), accept, kCorrection, problem)) return *parse_reply(*reply);
  endpoint_->counters().add(&model::CallCounters::fallbacks);
  spdlog::warn("llm landmarks: two malformed replies (the last: {}); the embedded extractor answers instead", problem);
  return fallback_->extract(instruction);
}

}  // namespace travel
