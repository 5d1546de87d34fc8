#include "common/model_client/model_endpoint.hpp"

#include <sstream>

#include "common/core/stable_hash.hpp"
#include "common/model_client/model_errors.hpp"

namespace travel::model {

ModelEndpoint::ModelEndpoint(std::string backend, ServerOptions options, std::shared_ptr<const ReplyCache> cache,
                             std::string stage)
    : backend_(std::move(backend)),
      counters_(std::make_shared<CallCounters>(stage.empty() ? backend_ : std::move(stage))),
      client_(std::move(options), counters_),
      cache_(std::move(cache)) {}

CacheKey ModelEndpoint::chat_key(const Conversation& conversation) const {
  const ServerOptions& o = client_.options();
  CacheKey key;
  key.backend = backend_;
  std::ostringstream model;
  model << o.model << " temperature=" << o.temperature << " max_tokens=" << o.max_tokens;
  key.model = model.str();
  nlohmann::json prompt = nlohmann::json::array();
  std::vector<std::string_view> images;
  for (const auto& message : conversation) {
    nlohmann::json parts = nlohmann::json::array();
    for (const auto& part : message.content) {
      if (part.kind == ContentPart::Kind::kText) {
        parts.push_back(part.data);
      } else {
        images.push_back(part.data);
        parts.push_back("<image " + std::to_string(images.size()) + ">");
      }
    }
    prompt.push_back({{"role", message.role}, {"content", parts}});
  }
  key.prompt = prompt.dump();
  key.image_hash = images.empty() ? "" : content_hash(images);
  return key;
}

std::string ModelEndpoint::chat(const Conversation& conversation, const AcceptReply& accept) const {
  if (!cache_) return client_.chat(conversation);
  const CacheKey key = chat_key(conversation);
  if (auto cached = cache_->find(key); cached && accept(*cached)) {
    counters_->add(&CallCounters::cache_hits);
    return *cached;
  }
  const std::string question = key.backend + '\n' + key.model + '\n' + key.image_hash + '\n' + key.prompt;
  std::promise<std::optional<std::string>> mine;
  if (const auto theirs = join_asking(question, mine)) {
    // Their answer, accepted or not (the caller's correction follows as for its own); when
    // theirs failed, this caller asks (or joins) again.
    if (const auto answer = theirs->get()) {
      counters_->add(&CallCounters::cache_hits);
      return *answer;
    }
    return chat(conversation, accept);
  }
  // The one who asked before may have stored its answer between our look-up and joining.
  if (auto cached = cache_->find(key); cached && accept(*cached)) {
    counters_->add(&CallCounters::cache_hits);
    finish_asking(question, mine, *cached);
    return *cached;
  }
  counters_->add(&CallCounters::cache_misses);
  std::string reply;
  try {
    reply = client_.chat(conversation);
  } catch (...) {
    finish_asking(question, mine, std::nullopt);
    throw;
  }
  if (accept(reply)) cache_->store(key, reply);
  finish_asking(question, mine, reply);
  return reply;
}

std::optional<ModelEndpoint::Answer> ModelEndpoint::join_asking(const std::string& question,
                                                                std::promise<std::optional<std::string>>& mine) const {
  std::lock_guard lock(asking_mutex_);
  if (const auto found = asking_.find(question); found != asking_.end()) return found->second;
  asking_.emplace(question, mine.get_future().share());
  return std::nullopt;
}

void ModelEndpoint::finish_asking(const std::string& question, std::promise<std::optional<std::string>>& mine,
                                  std::optional<std::string> answer) const {
  {
    std::lock_guard lock(asking_mutex_);
    asking_.erase(question);
  }
  mine.set_value(std::move(answer));
}

std::vector<float> ModelEndpoint::embed(const std::string& text) const {
  if (!cache_) return client_.embed(text);
  const ServerOptions& o = client_.options();
  const CacheKey key{backend_, o.model + (o.modality.empty() ? "" : " modality=" + o.modality), text, ""};
  if (auto cached = cache_->find(key)) {
    const auto parsed = nlohmann::json::parse(*cached, nullptr, false);
    if (parsed.is_array() && !parsed.empty()) {
      counters_->add(&CallCounters::cache_hits);
      return parsed.get<std::vector<float>>();
    }
  }
  counters_->add(&CallCounters::cache_misses);
  std::vector<float> embedding = client_.embed(text);
  cache_->store(key, nlohmann::json(embedding).dump());
  return embedding;
}

std::optional<std::string> ModelEndpoint::ask(Conversation conversation, const AcceptReply& accept,
                                              const std::string& correction, std::string& problem) const {
  const std::optional<CacheKey> first_key = cache_ ? std::optional(chat_key(conversation)) : std::nullopt;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    std::string reply;
    try {
      reply = chat(conversation, accept);
      if (accept(reply)) {
        // Remembered for the first question too, so that a repeated run asks nothing.
        if (attempt > 1 && first_key) cache_->store(*first_key, reply);
        return reply;
      }
      problem = "reply '" + reply.substr(0, 160) + "'";
    } catch (const MalformedReply& e) {
      problem = e.what();
    }
    counters_->add(&CallCounters::malformed_replies);
    conversation.push_back({"assistant", {ContentPart::text(reply)}});
    conversation.push_back({"user", {ContentPart::text(correction)}});
  }
  return std::nullopt;
}

}  // namespace travel::model
