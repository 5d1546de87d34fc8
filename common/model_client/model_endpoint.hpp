#pragma once
// A backend's way to its model: the OpenAI-compatible client behind the reply cache. Only
// replies the backend accepts are stored, so a malformed answer is asked again next time
// rather than remembered. With the cache on, a question another thread of this process is
// already asking waits for that answer instead of asking the server again.
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/model_client/openai_client.hpp"
#include "common/model_client/reply_cache.hpp"

namespace travel::model {

using AcceptReply = std::function<bool(const std::string& reply)>;

class ModelEndpoint {
 public:
  // `backend` names the backend in cache keys ("vlm-grounding"); `cache` may be null (no cache);
  // `stage` names the counters in a per-episode UsageSink ("grounding"; default: backend).
  ModelEndpoint(std::string backend, ServerOptions options, std::shared_ptr<const ReplyCache> cache,
                std::string stage = "");

  // The cached reply if one is stored and accepted, else the server's (stored if accepted).
  std::string chat(const Conversation& conversation, const AcceptReply& accept) const;
  std::vector<float> embed(const std::string& text) const;

  // Asks, and when the reply is not accepted (or the server's body is malformed) asks once
  // more with the bad reply and `correction` appended to the conversation. The accepted
  // reply, or nullopt after two malformed replies (each counted in malformed_replies) with
  // `problem` describing the last. Server errors propagate.
  std::optional<std::string> ask(Conversation conversation, const AcceptReply& accept, const std::string& correction,
                                 std::string& problem) const;

  CallCounters& counters() const { return *counters_; }
  std::shared_ptr<const CallCounters> shared_counters() const { return counters_; }
  const ServerOptions& options() const { return client_.options(); }

 private:
  CacheKey chat_key(const Conversation& conversation) const;
  using Answer = std::shared_future<std::optional<std::string>>;

  // The answer of the same question in flight, or nullopt when this caller asks (and must
  // finish_asking).
  std::optional<Answer> join_asking(const std::string& question, std::promise<std::optional<std::string>>& mine) const;
  void finish_asking(const std::string& question, std::promise<std::optional<std::string>>& mine,
                     std::optional<std::string> answer) const;

  std::string backend_;
  std::shared_ptr<CallCounters> counters_;
  OpenAiClient client_;
  std::shared_ptr<const ReplyCache> cache_;
  mutable std::mutex asking_mutex_;
  mutable std::unordered_map<std::string, Answer> asking_;  // questions in flight, by cache key
};

}  // namespace travel::model
