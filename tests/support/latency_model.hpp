#pragma once
// A stand-in model server that behaves as real ones do under load: every chat completion is
// answered after a fixed latency, and a prompt's first ask is now and then refused (429 with
// Retry-After: 1, or 503) or answered with a reply that does not parse, chosen by a hash of the
// prompt so that two runs of the same episodes meet the same faults. Landmark prompts get two
// landmarks of their own (from the instruction), grounding prompts a yes/no per landmark from a
// hash of the prompt, so every (episode, node) prompt is distinct. It counts the answers each
// distinct prompt got: more than one is a call made twice.
#include <atomic>
#include <cctype>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/support/stand_in_model_server.hpp"

namespace travel::testing {

class LatencyModel {
 public:
  explicit LatencyModel(std::chrono::milliseconds latency) : latency_(latency) {}

  void serve_on(StandInModelServer& server) {
    server.on_chat([this](const httplib::Request& request, httplib::Response& response) { answer(request, response); });
  }

  // Forget which prompts were asked and answered: the next run meets the same faults again.
  void reset() {
    std::lock_guard lock(mutex_);
    seen_.clear();
    answers_.clear();
    faults_ = 0;
  }
  // Answers (HTTP 200) given per distinct prompt, and how many prompts got more than one.
  std::map<std::size_t, int> answers() const {
    std::lock_guard lock(mutex_);
    return answers_;
  }
  int prompts_answered_twice() const {
    int twice = 0;
    for (const auto& [prompt, count] : answers()) twice += count > 1;
    return twice;
  }
  int faults() const {
    std::lock_guard lock(mutex_);
    return faults_;
  }

 private:
  void answer(const httplib::Request& request, httplib::Response& response) {
    const auto started = std::chrono::steady_clock::now();
    const auto body = nlohmann::json::parse(request.body);
    const std::size_t prompt = std::hash<std::string>{}(body["messages"].dump());
    bool first_ask = false;
    {
      std::lock_guard lock(mutex_);
      first_ask = seen_.insert(prompt).second;
    }
    std::this_thread::sleep_until(started + latency_);
    const std::size_t kind = prompt % 10;
    if (first_ask && (kind == 0 || kind == 1)) {
      count_fault();
      response.status = kind == 0 ? 429 : 503;
      if (kind == 0) response.set_header("Retry-After", "1");
      response.set_content(R"({"error": {"message": "busy"}})", "application/json");
      return;
    }
    std::string content;
    const std::string system = body["messages"][0]["content"].dump();
    const std::string task = body["messages"].back()["content"].dump();
    const bool correction = body["messages"].size() > 2;  // asked again after a malformed reply
    if (first_ask && kind == 2 && !correction) {
      count_fault();
      content = "I think so.";
    } else if (system.find("list the landmarks") != std::string::npos) {
      content = nlohmann::json::array({"hallway", "place-" + std::to_string(std::hash<std::string>{}(task) % 997)}).dump();
    } else {
      // From the first question alone, so that asking again after a malformed reply gets the
      // answer a first ask would have had.
      nlohmann::json column = nlohmann::json::array();
      std::size_t rest = std::hash<std::string>{}(body["messages"][1].dump()) / 10;
      for (int i = 0; i < numbered_lines(body); ++i, rest /= 2) column.push_back(rest % 2 ? "yes" : "no");
      content = column.dump();
    }
    {
      std::lock_guard lock(mutex_);
      ++answers_[prompt];
    }
    response.set_content(StandInModelServer::chat_reply(content), "application/json");
  }

  // The landmarks of a grounding prompt: the "1. hallway" lines of its first user message.
  static int numbered_lines(const nlohmann::json& body) {
    int count = 0;
    for (const auto& message : body["messages"]) {
      if (message["role"] != "user" || !message["content"].is_array()) continue;
      for (const auto& part : message["content"]) {
        if (part.value("type", "") != "text") continue;
        const std::string text = part.value("text", "");
        for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at + 1))
          if (at + 2 < text.size() && std::isdigit(static_cast<unsigned char>(text[at + 1])) && text.find(". ", at) == at + 2) ++count;
      }
      break;
    }
    return count;
  }

  void count_fault() {
    std::lock_guard lock(mutex_);
    ++faults_;
  }

  std::chrono::milliseconds latency_;
  mutable std::mutex mutex_;
  std::set<std::size_t> seen_;
  std::map<std::size_t, int> answers_;
  int faults_ = 0;
};

}  // namespace travel::testing
