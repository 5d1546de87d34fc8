// `travel serve --http HOST:PORT`: navigation as an HTTP/JSON service (cpp-httplib), in front
// of running services (--coordinator) or in-process (--in-process).
//   POST /v1/navigate  {"scan", "start", "instruction", "heading"?, "id"?} -> the episode's
//                      record (episodes.jsonl form); 400 {"error", "field"} for bad input,
//                      500 {"error", "record"} when the episode failed
//   GET  /v1/scans     {"scans": [{"scan", "viewpoints"}]}
//   GET  /healthz      {"status": "ok"}
// Loopback only unless --allow-remote, which needs --token-file: then every request must carry
// "Authorization: Bearer <the file's first line>" (401 otherwise). Prints "listening URL" when
// it accepts requests; SIGTERM or SIGINT stops it. A body over --max-body-bytes is a 413 before
// it is read; a client that sends nothing for --read-timeout-s is disconnected. No answer names
// a path of the server's data root.
#include <spdlog/spdlog.h>

#include <atomic>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "command_config.hpp"
#include "commands.hpp"
#include "common/core/option_text.hpp"
#include "common/net/security_flags.hpp"
#include "common/net/termination_signal.hpp"
#include "common/run/navigator.hpp"
#include "listen_address.hpp"

// After Eigen (through navigator.hpp): a system header httplib pulls in defines `res`.
#include <httplib.h>

namespace travel::cli {

namespace {

struct ServeArguments {
  std::string http = "127.0.0.1:8080";
  std::filesystem::path config;
  std::optional<std::filesystem::path> data;
  std::optional<std::filesystem::path> observations;
  std::optional<std::string> map;
  bool in_process = false;
  std::optional<std::string> coordinator;
  bool allow_remote = false;
  std::optional<std::filesystem::path> token_file;
  int threads = 16;
  size_t max_body_bytes = 64 * 1024;
  int read_timeout_s = 5;
  net::SecurityFlags security;
};

void reply(httplib::Response& response, int status, const nlohmann::json& body) {
  response.status = status;
  response.set_content(body.dump(), "application/json");
}

void bad_request(httplib::Response& response, const std::string& field, const std::string& message) {
  reply(response, 400, {{"error", message}, {"field", field}});
}

// An error text as a caller may see it: every mention of the data root (the server's own file
// system), as given and as an absolute path, replaced by "<data root>". A root given as one
// bare word ("data") is left alone where it is given so: it would match words of the text.
std::string for_callers(std::string message, const std::vector<std::string>& data_roots) {
  const std::string stand_in = "<data root>";
  for (const auto& root : data_roots) {
    if (root.empty()) continue;
    for (size_t at = message.find(root); at != std::string::npos; at = message.find(root, at + stand_in.size()))
      message.replace(at, root.size(), stand_in);
  }
  return message;
}

// The request's fields; throws BadNavigation naming the one at fault.
NavigationRequest parse_request(const std::string& body) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(body);
  } catch (const nlohmann::json::exception& e) {
    throw BadNavigation("body", std::string("the body is not JSON: ") + e.what());
  }
  if (!j.is_object()) throw BadNavigation("body", "the body must be a JSON object");
  NavigationRequest r;
  const auto text = [&](const char* key, std::string& out, bool required) {
    if (!j.contains(key)) {
      if (required) throw BadNavigation(key, std::string("field '") + key + "' is missing");
      return;
    }
    if (!j[key].is_string()) throw BadNavigation(key, std::string("field '") + key + "' must be a string");
    out = j[key].get<std::string>();
  };
  text("scan", r.scan, true);
  text("start", r.start, true);
  text("instruction", r.instruction, true);
  text("id", r.id, false);
  if (j.contains("heading")) {
    if (!j["heading"].is_number()) throw BadNavigation("heading", "field 'heading' must be a number (radians)");
    r.heading = j["heading"].get<double>();
  }
  return r;
}

std::string read_token(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string token;
  if (!in || !std::getline(in, token)) throw Error("--token-file " + file.string() + " cannot be read");
  while (!token.empty() && (token.back() == '\r' || token.back() == ' ')) token.pop_back();
  if (token.size() < 16) throw Error("--token-file " + file.string() + ": the token must be at least 16 characters");
  return token;
}

int serve_command(const ServeArguments& args) {
  const auto [host, port] = parse_listen_address(args.http);
  if (!is_loopback(host) && !(args.allow_remote && args.token_file))
    throw Error("--http " + args.http + " is not loopback: pass --allow-remote and --token-file to serve other hosts");
  if (!args.in_process && !args.coordinator) throw Error("travel serve needs --in-process or --coordinator ENDPOINT");
  const std::string token = args.token_file ? read_token(*args.token_file) : "";

  const Config config = command_config(args.config, {args.data, args.observations, args.map});
  // Before any thread starts (the navigator's): the signals are blocked in every later thread.
  httplib::Server server;
  std::atomic<bool> stop_requested{false};
  net::TerminationSignalWatcher signals([&server, &stop_requested](int) {
    stop_requested = true;
    server.stop();
  });
  const auto navigator = args.coordinator
                             ? std::make_unique<Navigator>(config, *args.coordinator,
                                                           net::resolve_security({}, args.security, {.connects = true}))
                             : std::make_unique<Navigator>(config, std::max(1, args.threads));

  const std::filesystem::path given_root = navigator->data_root().root();
  std::string absolute_root = std::filesystem::absolute(given_root).lexically_normal().string();
  while (absolute_root.size() > 1 && absolute_root.back() == '/') absolute_root.pop_back();
  std::vector<std::string> data_root = {absolute_root};
  if (given_root.string().find('/') != std::string::npos) data_root.push_back(given_root.string());
  const size_t max_body = args.max_body_bytes;
  const auto too_large = [max_body](httplib::Response& response) {
    reply(response, 413, {{"error", "the body is over " + std::to_string(max_body) + " bytes (--max-body-bytes)"},
                          {"field", "body"}});
  };
  server.set_payload_max_length(max_body);  // checked against Content-Length before the body is read
  server.set_read_timeout(std::chrono::seconds(args.read_timeout_s));
  server.set_keep_alive_timeout(args.read_timeout_s);
  // httplib's own refusals (413 over the limit, 400 for a request it cannot read) come without a
  // body: given one in the form of the others.
  server.set_error_handler(httplib::Server::HandlerWithResponse([too_large](const httplib::Request&, httplib::Response& response) {
    if (!response.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    if (response.status == 413) {
      too_large(response);
    } else {
      const int status = response.status;
      reply(response, status, {{"error", status == 400 ? std::string("the request could not be read")
                                                       : "HTTP status " + std::to_string(status)}});
    }
    return httplib::Server::HandlerResponse::Handled;
  }));
  const int threads = std::max(1, args.threads);
  server.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  server.set_pre_routing_handler([&token](const httplib::Request& request, httplib::Response& response) {
    if (token.empty() || request.get_header_value("Authorization") == "Bearer " + token)
      return httplib::Server::HandlerResponse::Unhandled;
    reply(response, 401, {{"error", "missing or wrong bearer token"}});
    return httplib::Server::HandlerResponse::Handled;
  });
  server.Get("/healthz", [](const httplib::Request&, httplib::Response& response) { reply(response, 200, {{"status", "ok"}}); });
  server.Get("/v1/scans", [&navigator](const httplib::Request&, httplib::Response& response) {
    nlohmann::json scans = nlohmann::json::array();
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(navigator->data_root().root() / "mp3d" / "connectivity")) {
      const std::string name = entry.path().filename().string(), suffix = "_connectivity.json";
      if (name.ends_with(suffix)) names.push_back(name.substr(0, name.size() - suffix.size()));
    }
    std::sort(names.begin(), names.end());
    for (const auto& scan : names)
      scans.push_back({{"scan", scan}, {"viewpoints", navigator->graphs().scene(scan)->full_graph().size()}});
    reply(response, 200, {{"scans", scans}});
  });
  server.Post("/v1/navigate", [&navigator, &data_root, max_body, too_large](const httplib::Request& request,
                                                                             httplib::Response& response) {
    if (request.body.size() > max_body) return too_large(response);  // chunked: no Content-Length to check first
    Episode episode;
    try {
      episode = navigator->episode(parse_request(request.body));
    } catch (const BadNavigation& e) {
      return bad_request(response, e.field(), for_callers(e.what(), data_root));
    }
    try {
      nlohmann::json record = navigator->navigate(episode);
      if (record["error"].is_string()) {
        record["error"] = for_callers(record["error"].get<std::string>(), data_root);
        return reply(response, 500, {{"error", record["error"]}, {"record", record}});
      }
      reply(response, 200, record);
    } catch (const std::exception& e) {
      reply(response, 500, {{"error", for_callers(e.what(), data_root)}});
    }
  });
  server.set_exception_handler([&data_root](const httplib::Request&, httplib::Response& response, std::exception_ptr ep) {
    std::string what = "internal error";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    reply(response, 500, {{"error", for_callers(what, data_root)}});
  });

  const int bound = port == 0 ? server.bind_to_any_port(host) : (server.bind_to_port(host, port) ? port : -1);
  if (bound <= 0) throw Error("--http " + args.http + ": could not bind (in use, or not an address of this host)");
  raise_listen_backlog(bound);
  if (stop_requested) return 0;
  std::cout << "listening http://" << host << ":" << bound << std::endl;
  spdlog::info("travel serve: {} on http://{}:{}", args.coordinator ? "services at " + *args.coordinator : "in-process",
               host, bound);
  server.listen_after_bind();
  return 0;
}

}  // namespace

CommandAction add_serve_command(CLI::App& command) {
  const auto args = std::make_shared<ServeArguments>();
  command.add_option("--http", args->http, "HOST:PORT to listen on (port 0: any free one)")->capture_default_str();
  command.add_option("--config", args->config, option_text::kConfig);
  command.add_option("--data", args->data, option_text::kData);
  command.add_option("--observations", args->observations, option_text::kObservations);
  command.add_option("--map", args->map, option_text::kMap);
  auto* local = command.add_flag("--in-process", args->in_process, "compute each path in this process");
  auto* remote = command.add_option("--coordinator", args->coordinator, "ask running services at this endpoint");
  local->excludes(remote);
  command.add_flag("--allow-remote", args->allow_remote, "listen on an address other than loopback (needs --token-file)");
  command.add_option("--token-file", args->token_file, "a file whose first line is the bearer token every request must carry");
  command.add_option("--threads", args->threads, "requests answered at once")->capture_default_str();
  command.add_option("--max-body-bytes", args->max_body_bytes, "a longer request body is refused (413) unread")
      ->capture_default_str()
      ->check(CLI::Range(size_t{1}, size_t{1} << 30));
  command.add_option("--read-timeout-s", args->read_timeout_s, "a client that sends nothing for this long is disconnected")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600));
  net::add_security_flags(command, args->security, {.connects = true});
  return [args] { return serve_command(*args); };
}

}  // namespace travel::cli
