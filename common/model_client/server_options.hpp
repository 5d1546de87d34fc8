#pragma once
// How to reach one OpenAI-compatible model server (vLLM, Ollama's /v1, llama.cpp server,
// OpenAI) and how patiently: read from a backend's options, e.g.
//   base_url: http://127.0.0.1:8000/v1   model: meta-llama/Llama-3.1-8B-Instruct
//   api_key_env: OPENAI_API_KEY          # the NAME of the variable; the key is never logged
//   temperature: 0   max_tokens: 256   timeout_s: 60   max_concurrency: 8
//   retries: 4   backoff_initial_ms: 500   backoff_max_ms: 20000   retry_after_max_s: 120
//   unreachable_timeout_s: 60
#include <string>

#include "common/model_client/option_reader.hpp"

namespace travel::model {

struct RetryPolicy {
  int retries = 4;                 // further attempts after the first, on 429/5xx/connection errors
  int backoff_initial_ms = 500;    // the delay before retry 1; doubles each retry
  int backoff_max_ms = 20000;      // the doubling stops here
  int retry_after_max_ms = 120000; // a server's Retry-After is honoured up to this
  // A server that cannot be reached (refused, reset, timed out) is tried again, past `retries`,
  // until it has been unreachable this long (a restart); after that every call fails at once.
  int unreachable_timeout_ms = 60000;
};

struct ServerOptions {
  std::string base_url;     // without the trailing /chat/completions
  std::string model;
  std::string api_key_env;  // empty: no Authorization header
  double temperature = 0.0;
  int max_tokens = 512;
  double timeout_s = 60.0;  // per HTTP attempt
  int max_concurrency = 8;  // requests in flight at once from one backend instance
  bool keep_alive = true;   // reuse connections (false: one per request, for a proxy that cannot)
  // `pricing: {input_per_mtok, output_per_mtok}`: USD per million prompt / completion tokens
  // (0: not priced). What this host pays: not a method option.
  double input_per_mtok = 0.0, output_per_mtok = 0.0;
  std::string modality;     // embeddings only: the infinity server's `modality` field ("text"); empty: not sent
  RetryPolicy retry;
};

// Reads the fields above from `reader`; base_url and model are required.
ServerOptions read_server_options(OptionReader& reader);

// The API key from the environment variable the options name ("" when none is named);
// throws travel::Error naming the variable (never its value) when it is named but unset.
std::string api_key(const ServerOptions& options);

}  // namespace travel::model
