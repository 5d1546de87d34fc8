#pragma once
// One client for every OpenAI-compatible server (vLLM, Ollama's /v1, llama.cpp server,
// OpenAI) over libcurl:
//   chat():  POST {base_url}/chat/completions, text and image_url parts
//            ({"type":"image_url","image_url":{"url":"data:image/jpeg;base64,..."}});
//   embed(): POST {base_url}/embeddings, {"model", "input": [text]} plus `modality` when set
//            (the infinity server's field).
// At most options.max_concurrency requests are in flight per client; 429 and 5xx are retried
// with backoff (Retry-After honoured) `retries` times; a server that cannot be reached is tried
// again until it has been unreachable for unreachable_timeout (shared by every call of the
// client, so once a server is gone each call fails at once). Token usage and request
// counts go to the counters. Safe to call from many threads. The API key is sent as a bearer
// token and appears in no message or log.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <random>
#include <semaphore>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/model_client/connection_pool.hpp"
#include "common/model_client/call_counters.hpp"
#include "common/model_client/chat_message.hpp"
#include "common/model_client/server_options.hpp"

namespace travel::model {

class OpenAiClient {
 public:
  // Reads the API key from the named environment variable now (throws travel::Error naming
  // the variable if it is unset).
  OpenAiClient(ServerOptions options, std::shared_ptr<CallCounters> counters);
  OpenAiClient(const OpenAiClient&) = delete;
  OpenAiClient& operator=(const OpenAiClient&) = delete;

  // The text of choices[0].message.content. Throws ServerError or MalformedReply.
  std::string chat(const Conversation& conversation) const;
  // data[0].embedding. Throws ServerError or MalformedReply.
  std::vector<float> embed(const std::string& text) const;

  const ServerOptions& options() const { return options_; }
  CallCounters& counters() const { return *counters_; }

  // The JSON body chat() sends (tests and the cache key read it).
  nlohmann::json chat_body(const Conversation& conversation) const;

 private:
  // The parsed JSON reply of a 2xx answer, after retries.
  nlohmann::json post(const std::string& endpoint, const nlohmann::json& body) const;
  void record_usage(const nlohmann::json& reply) const;

  ServerOptions options_;
  std::string api_key_;
  std::shared_ptr<CallCounters> counters_;
  mutable std::counting_semaphore<4096> slots_;
  mutable ConnectionPool connections_;  // at most max_concurrency handles, each keeping its connection
  // Steady-clock milliseconds since the server stopped answering at all; 0 while it answers.
  mutable std::atomic<std::int64_t> unreachable_since_ms_{0};
  mutable std::mutex rng_mutex_;
  mutable std::mt19937_64 rng_;
};

}  // namespace travel::model
