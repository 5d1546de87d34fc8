// travel-bench-model-server: an OpenAI-compatible stand-in for a VLM, for the grounding
// scaling benchmark (bench/grounding_scaling.sh). Every /v1/chat/completions request is
// answered after a fixed delay, as a busy model server would, with enough server threads that
// the delay, not the server, is what each call costs. A grounding prompt (the VlmGrounder's
// numbered landmark list) gets one "yes"/"no" per landmark, drawn from a hash of the request's
// images and the landmark, so the same node and landmark always get the same answer (asked
// again after a malformed reply too: the answer is read from the first question).
// --faults: like a real server under load, a prompt's first ask is refused now and then (429
// with Retry-After: 1, or 503) or answered with text that does not parse, by a hash of the
// prompt (about 1 in 10 each), so two runs of the same episodes meet the same faults.
// GET /requests: chat completions answered; GET /stats: a JSON of answers, distinct prompts,
// prompts answered more than once (a call made twice), faults, the most requests in flight and
// the connections they came on.
// Prints "listening <port>" once it accepts connections; stops on SIGTERM/SIGINT.
#include <httplib.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <pthread.h>
#include <signal.h>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>

namespace {

uint64_t fnv1a(const std::string& text, uint64_t h = 14695981039346656037ull) {
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

// The landmarks of a VlmGrounder prompt ("1. hallway\n2. kitchen\n...") and a hash of its images.
std::string grounding_answer(const nlohmann::json& body, double yes_share) {
  uint64_t images = 14695981039346656037ull;
  std::vector<std::string> landmarks;
  static const std::regex numbered(R"(^\d+\. (.*)$)");
  const auto& messages = body.at("messages");
  const auto& question = messages.size() > 1 ? messages.at(1) : messages.back();  // the first user message
  if (!question.at("content").is_array()) return "[]";
  for (const auto& part : question.at("content")) {
    if (part.value("type", "") == "image_url") images = fnv1a(part["image_url"].value("url", ""), images);
    if (part.value("type", "") != "text") continue;
    std::istringstream lines(part.value("text", ""));
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (std::regex_match(line, m, numbered)) landmarks.push_back(m[1]);
    }
  }
  nlohmann::json answer = nlohmann::json::array();
  for (const auto& l : landmarks) {
    const double u = static_cast<double>(fnv1a(l, images) % 10000) / 10000.0;
    answer.push_back(u < yes_share ? "yes" : "no");
  }
  return answer.dump();
}

}  // namespace

int main(int argc, char** argv) {
  int port = 0, delay_ms = 100, threads = 256;
  double yes_share = 0.5;
  bool faults = false;
  CLI::App app{"travel-bench-model-server: a stand-in VLM answering after a fixed delay"};
  bool nagle = false;
  app.add_option("--port", port, "port on 127.0.0.1 (0: any free one)")->capture_default_str();
  app.add_option("--delay-ms", delay_ms, "how long each chat completion takes")->capture_default_str();
  app.add_option("--threads", threads, "server threads (requests answered at once)")->capture_default_str();
  app.add_option("--yes-share", yes_share, "share of grounding answers that are yes")->capture_default_str();
  app.add_flag("--nagle", nagle, "leave Nagle's algorithm on (as cpp-httplib does by default)");
  app.add_flag("--faults", faults, "refuse (429, 503) or garble about 1 in 10 prompts each on their first ask");
  CLI11_PARSE(app, argc, argv);

  // SIGTERM/SIGINT are taken by one thread (sigwait), not a handler.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  httplib::Server server;
  server.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  // As model servers do: a connection serves request after request (httplib's default closes it
  // after 5), and a reply is not held back waiting for the ACK of its headers (Nagle).
  server.set_keep_alive_max_count(1000000);
  server.set_tcp_nodelay(!nagle);
  std::set<std::string> peers;  // "address:port" of each connection the chat completions came on
  std::atomic<long> requests{0};
  std::atomic<int> in_flight{0}, most_in_flight{0};
  std::mutex stats_mutex;
  std::unordered_map<uint64_t, int> answers;  // per distinct prompt
  std::unordered_set<uint64_t> asked;
  long fault_count = 0;
  server.Post("/v1/chat/completions", [&](const httplib::Request& request, httplib::Response& response) {
    const auto started = std::chrono::steady_clock::now();
    const auto body = nlohmann::json::parse(request.body, nullptr, false);
    if (body.is_discarded() || !body.contains("messages")) {
      response.status = 400;
      response.set_content(R"({"error": {"message": "body is not a chat completion request"}})", "application/json");
      return;
    }
    {
      std::lock_guard lock(stats_mutex);
      peers.insert(request.remote_addr + ":" + std::to_string(request.remote_port));
    }
    const int now_in_flight = ++in_flight;
    for (int seen = most_in_flight; now_in_flight > seen && !most_in_flight.compare_exchange_weak(seen, now_in_flight);) {
    }
    const uint64_t prompt = fnv1a(body["messages"].dump());
    const bool correction = body["messages"].size() > 2;
    bool first_ask = false;
    {
      std::lock_guard lock(stats_mutex);
      first_ask = asked.insert(prompt).second;
    }
    const int fault = faults && first_ask ? static_cast<int>(prompt % 10) : -1;
    std::string content = grounding_answer(body, yes_share);
    std::this_thread::sleep_until(started + std::chrono::milliseconds(delay_ms));
    --in_flight;
    if (fault == 0 || fault == 1) {
      {
        std::lock_guard lock(stats_mutex);
        ++fault_count;
      }
      response.status = fault == 0 ? 429 : 503;
      if (fault == 0) response.set_header("Retry-After", "1");
      response.set_content(R"({"error": {"message": "busy"}})", "application/json");
      return;
    }
    if (fault == 2 && !correction) {
      std::lock_guard lock(stats_mutex);
      ++fault_count;
      content = "I think so.";
    }
    {
      std::lock_guard lock(stats_mutex);
      ++answers[prompt];
    }
    ++requests;
    response.set_content(nlohmann::json{{"id", "stand-in"},
                                        {"object", "chat.completion"},
                                        {"choices", {{{"index", 0}, {"message", {{"role", "assistant"}, {"content", content}}}}}},
                                        {"usage", {{"prompt_tokens", 100}, {"completion_tokens", 5}}}}
                             .dump(),
                         "application/json");
  });
  server.Get("/requests", [&](const httplib::Request&, httplib::Response& response) {
    response.set_content(std::to_string(requests.load()), "text/plain");
  });
  server.Get("/stats", [&](const httplib::Request&, httplib::Response& response) {
    std::lock_guard lock(stats_mutex);
    long twice = 0;
    for (const auto& [prompt, count] : answers) twice += count > 1;
    response.set_content(nlohmann::json{{"answers", requests.load()},
                                        {"connections", peers.size()},
                                        {"prompts", answers.size()},
                                        {"answered_twice", twice},
                                        {"faults", fault_count},
                                        {"max_in_flight", most_in_flight.load()}}
                             .dump(),
                         "application/json");
  });
  const int bound = port ? (server.bind_to_port("127.0.0.1", port) ? port : -1) : server.bind_to_any_port("127.0.0.1");
  if (bound <= 0) {
    std::cerr << "travel-bench-model-server: cannot bind 127.0.0.1:" << port << "\n";
    return 2;
  }
  std::thread stopper([&server, signals] {
    int signal = 0;
    sigwait(&signals, &signal);
    server.stop();
  });
  stopper.detach();
  std::cout << "listening " << bound << std::endl;
  server.listen_after_bind();
  std::cerr << "travel-bench-model-server: " << requests.load() << " chat completions answered\n";
  return 0;
}
