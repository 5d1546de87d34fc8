#include "common/model_client/openai_client.hpp"

#include <curl/curl.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include "common/core/abandonment.hpp"
#include "common/model_client/backoff.hpp"
#include "common/model_client/base64.hpp"
#include "common/model_client/model_activity.hpp"
#include "common/model_client/model_errors.hpp"
#include "common/model_client/openai_replies.hpp"

namespace travel::model {

namespace {

void init_curl_once() {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

size_t append_body(char* data, size_t size, size_t count, void* out) {
  static_cast<std::string*>(out)->append(data, size * count);
  note_model_activity();
  return size * count;
}

// libcurl calls this often while a transfer goes on, and about once a second while it waits.
int transfer_going_on(void*, curl_off_t, curl_off_t, curl_off_t, curl_off_t) {
  note_model_activity();
  return 0;
}

std::int64_t steady_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A backoff slept in slices, each counted as activity: waiting out a retry is not being stuck.
void wait_out(std::chrono::milliseconds delay) {
  const auto until = std::chrono::steady_clock::now() + delay;
  for (auto now = std::chrono::steady_clock::now(); now < until; now = std::chrono::steady_clock::now()) {
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(until - now, std::chrono::milliseconds(500)));
    note_model_activity();
  }
}

struct Attempt {
  CURLcode curl = CURLE_OK;
  long status = 0;
  std::string body;
  std::optional<std::chrono::milliseconds> retry_after;
  std::string curl_message;
};

bool retryable(const Attempt& a) {
  if (a.curl != CURLE_OK) return a.curl != CURLE_URL_MALFORMAT && a.curl != CURLE_UNSUPPORTED_PROTOCOL;
  return a.status == 429 || a.status >= 500;
}

std::string describe(const Attempt& a) {
  if (a.curl != CURLE_OK) return a.curl_message;
  std::string snippet = a.body.substr(0, 300);
  return "HTTP " + std::to_string(a.status) + (snippet.empty() ? "" : ": " + snippet);
}

class Slot {
 public:
  explicit Slot(std::counting_semaphore<4096>& s) : s_(s) { s_.acquire(); }
  ~Slot() { s_.release(); }
  Slot(const Slot&) = delete;
  Slot& operator=(const Slot&) = delete;

 private:
  std::counting_semaphore<4096>& s_;
};

Attempt send_once(ConnectionPool& connections, const std::string& url, const std::string& body,
                  const std::string& api_key, double timeout_s, bool keep_alive) {
  Attempt a;
  CURL* curl = connections.take();
  if (!curl) {
    a.curl = CURLE_FAILED_INIT;
    a.curl_message = "libcurl could not start a request";
    return a;
  }
  curl_slist* headers = curl_slist_append(nullptr, "Content-Type: application/json");
  if (!api_key.empty()) headers = curl_slist_append(headers, ("Authorization: Bearer " + api_key).c_str());
  char error[CURL_ERROR_SIZE] = {0};
  curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
  curl_easy_setopt(curl, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(curl, CURLOPT_POSTFIELDS, body.data());
  curl_easy_setopt(curl, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body.size()));
  curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, append_body);
  curl_easy_setopt(curl, CURLOPT_WRITEDATA, &a.body);
  curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, static_cast<long>(timeout_s * 1000));
  curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(curl, CURLOPT_ERRORBUFFER, error);
  curl_easy_setopt(curl, CURLOPT_XFERINFOFUNCTION, transfer_going_on);
  curl_easy_setopt(curl, CURLOPT_NOPROGRESS, 0L);
  curl_easy_setopt(curl, CURLOPT_HTTP_VERSION, static_cast<long>(CURL_HTTP_VERSION_2TLS));
  curl_easy_setopt(curl, CURLOPT_TCP_KEEPALIVE, 1L);
  if (!keep_alive) curl_easy_setopt(curl, CURLOPT_FORBID_REUSE, 1L);
  a.curl = curl_easy_perform(curl);
  if (a.curl == CURLE_OK) {
    curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &a.status);
    curl_header* header = nullptr;
    if (curl_easy_header(curl, "Retry-After", 0, CURLH_HEADER, -1, &header) == CURLHE_OK)
      a.retry_after = parse_retry_after(header->value);
  } else {
    a.curl_message = std::string(curl_easy_strerror(a.curl)) + (error[0] ? std::string(" (") + error + ")" : "");
  }
  // The idle handle's options still point at `headers`: take() resets them before any use.
  connections.give_back(curl, keep_alive && a.curl == CURLE_OK);
  curl_slist_free_all(headers);
  return a;
}

}  // namespace

OpenAiClient::OpenAiClient(ServerOptions options, std::shared_ptr<CallCounters> counters)
    : options_(std::move(options)),
      api_key_(api_key(options_)),
      counters_(counters ? std::move(counters) : std::make_shared<CallCounters>()),
      slots_(options_.max_concurrency),
      rng_(std::random_device{}()) {
  init_curl_once();
}

nlohmann::json OpenAiClient::chat_body(const Conversation& conversation) const {
  nlohmann::json messages = nlohmann::json::array();
  for (const auto& message : conversation) {
    // Text alone goes as a plain string, which every OpenAI-compatible server takes (some
    // refuse a list of parts without an image); parts only where there are images.
    const bool text_only = std::all_of(message.content.begin(), message.content.end(),
                                       [](const ContentPart& p) { return p.kind == ContentPart::Kind::kText; });
    if (text_only) {
      std::string text;
      for (const auto& part : message.content) text += (text.empty() ? "" : "\n") + part.data;
      messages.push_back({{"role", message.role}, {"content", text}});
      continue;
    }
    nlohmann::json parts = nlohmann::json::array();
    for (const auto& part : message.content) {
      if (part.kind == ContentPart::Kind::kText)
        parts.push_back({{"type", "text"}, {"text", part.data}});
      else
        parts.push_back({{"type", "image_url"}, {"image_url", {{"url", "data:image/jpeg;base64," + base64_encode(part.data)}}}});
    }
    messages.push_back({{"role", message.role}, {"content", parts}});
  }
  return {{"model", options_.model},
          {"messages", messages},
          {"temperature", options_.temperature},
          {"max_tokens", options_.max_tokens}};
}

std::string OpenAiClient::chat(const Conversation& conversation) const {
  return chat_reply_text(post("/chat/completions", chat_body(conversation)), options_.base_url + "/chat/completions");
}

std::vector<float> OpenAiClient::embed(const std::string& text) const {
  nlohmann::json body{{"model", options_.model}, {"input", nlohmann::json::array({text})}};
  if (!options_.modality.empty()) body["modality"] = options_.modality;
  return embedding_reply_values(post("/embeddings", body), options_.base_url + "/embeddings");
}

nlohmann::json OpenAiClient::post(const std::string& endpoint, const nlohmann::json& body) const {
  const std::string url = options_.base_url + endpoint;
  const std::string payload = body.dump();
  const auto& policy = options_.retry;
  Attempt last;
  int http_retries = 0;  // after an HTTP error; an unreachable server has its own budget
  for (int attempt = 1;; ++attempt) {
    if (attempt > 1) {
      std::chrono::milliseconds delay;
      {
        std::lock_guard lock(rng_mutex_);
        delay = backoff_delay(policy, attempt - 1, last.retry_after, rng_);
      }
      spdlog::debug("model server {}: {}; retry {} in {} ms", url, describe(last), attempt - 1, delay.count());
      counters_->add(&CallCounters::retries);
      wait_out(delay);
    }
    {
      Slot slot(slots_);
      if (work_abandoned())
        throw ServerError("not asked: the request this call belongs to was given to another worker meanwhile");
      counters_->add(&CallCounters::http_requests);
      note_model_activity();
      last = send_once(connections_, url, payload, api_key_, options_.timeout_s, options_.keep_alive);
      note_model_activity();
    }
    if (last.curl == CURLE_OK) unreachable_since_ms_.store(0);
    if (last.curl == CURLE_OK && last.status >= 200 && last.status < 300) {
      nlohmann::json reply;
      try {
        reply = parse_reply_body(last.body, url);
      } catch (const MalformedReply&) {
        counters_->add(&CallCounters::failures);
        throw;
      }
      counters_->add(&CallCounters::calls);
      record_usage(reply);
      return reply;
    }
    if (!retryable(last)) break;
    if (last.curl != CURLE_OK) {
      // Unreachable: tried again while the outage is shorter than the timeout; once it is not,
      // this and every later call fail at once.
      std::int64_t since = 0;
      const std::int64_t now = steady_ms();
      unreachable_since_ms_.compare_exchange_strong(since, now);
      const std::int64_t outage = now - (since == 0 ? now : since);
      if (outage >= policy.unreachable_timeout_ms) {
        counters_->add(&CallCounters::failures);
        throw ServerError("model server " + url + " is unreachable (" + describe(last) + ") and has been for " +
                          std::to_string(outage / 1000) + " s (unreachable_timeout_s: " +
                          std::to_string(policy.unreachable_timeout_ms / 1000) + ")");
      }
      continue;
    }
    if (++http_retries > policy.retries) break;
  }
  counters_->add(&CallCounters::failures);
  throw ServerError("model server " + url + ": " + describe(last) +
                    (retryable(last) ? " (after " + std::to_string(1 + policy.retries) + " attempts)" : ""));
}

void OpenAiClient::record_usage(const nlohmann::json& reply) const {
  const auto it = reply.find("usage");
  if (it == reply.end() || !it->is_object()) return;
  const auto count = [&](const char* key) -> int64_t {
    const auto field = it->find(key);
    return field != it->end() && field->is_number_integer() ? field->get<int64_t>() : 0;
  };
  const int64_t prompt = count("prompt_tokens"), completion = count("completion_tokens");
  counters_->add(&CallCounters::prompt_tokens, prompt);
  counters_->add(&CallCounters::completion_tokens, completion);
  // USD per million tokens = 1e-6 USD per token = 1e3 nano-USD per token.
  const double nano = 1e3 * (static_cast<double>(prompt) * options_.input_per_mtok +
                             static_cast<double>(completion) * options_.output_per_mtok);
  if (nano > 0) counters_->add(&CallCounters::cost_nano_usd, static_cast<int64_t>(std::llround(nano)));
}

}  // namespace travel::model
