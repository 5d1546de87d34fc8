#include "serve_command.hpp"

#include <spdlog/spdlog.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <fstream>
#include <iostream>

#include "command_config.hpp"
#include "common/core/option_text.hpp"
#include "common/net/termination_signal.hpp"
#include "navigator.hpp"

// After Eigen (through navigator.hpp): a system header httplib pulls in defines `res`.
#include <httplib.h>

namespace travel::cli {

namespace {

// Debian's compiled cpp-httplib listens with a backlog of 5: a burst of clients overflows it,
// and some connections are reset. Linux lets listen() be called again on the listening socket
// (found among this process's descriptors by its port) to raise it.
void raise_listen_backlog(int port) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    int fd = -1;
    try {
      fd = std::stoi(entry.path().filename().string());
    } catch (const std::exception&) {
      continue;
    }
    int listening = 0;
    socklen_t size = sizeof listening;
    sockaddr_storage address{};
    socklen_t address_size = sizeof address;
    if (::getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &listening, &size) != 0 || !listening) continue;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &address_size) != 0) continue;
    const int bound = address.ss_family == AF_INET ? ntohs(reinterpret_cast<sockaddr_in*>(&address)->sin_port)
                    : address.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&address)->sin6_port)
                                                    : -1;
    if (bound == port) ::listen(fd, SOMAXCONN);
  }
}

bool is_loopback(const std::string& host) { return host == "127.0.0.1" || host == "localhost" || host == "::1"; }

void reply(httplib::Response& response, int status, const nlohmann::json& body) {
  response.status = status;
  response.set_content(body.dump(), "application/json");
}

void bad_request(httplib::Response& response, const std::string& field, const std::string& message) {
  reply(response, 400, {{"error", message}, {"field", field}});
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

}  // namespace

void add_serve_options(CLI::App& command, ServeArguments& args) {
  command.add_option("--http", args.http, "HOST:PORT to listen on (port 0: any free one)")->capture_default_str();
  command.add_option("--config", args.config, option_text::kConfig);
  command.add_option("--data", args.data, option_text::kData);
  command.add_option("--observations", args.observations, option_text::kObservations);
  command.add_option("--map", args.map, option_text::kMap);
  auto* local = command.add_flag("--in-process", args.in_process, "compute each path in this process");
  auto* remote = command.add_option("--coordinator", args.coordinator, "ask running services at this endpoint");
  local->excludes(remote);
  command.add_flag("--allow-remote", args.allow_remote, "listen on an address other than loopback (needs --token-file)");
  command.add_option("--token-file", args.token_file, "a file whose first line is the bearer token every request must carry");
  command.add_option("--threads", args.threads, "requests answered at once")->capture_default_str();
  net::add_security_flags(command, args.security, {.connects = true});
}

int serve_command(const ServeArguments& args) {
  const auto colon = args.http.rfind(':');
  if (colon == std::string::npos || colon == 0) throw Error("--http " + args.http + " is not HOST:PORT");
  std::string host = args.http.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);  // [::1]
  const std::string port_text = args.http.substr(colon + 1);
  if (port_text.empty() || port_text.size() > 5 || port_text.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(port_text) > 65535)
    throw Error("--http " + args.http + ": the port must be a number 0-65535");
  const int port = std::stoi(port_text);
  if (!is_loopback(host) && !(args.allow_remote && args.token_file))
    throw Error("--http " + args.http + " is not loopback: pass --allow-remote and --token-file to serve other hosts");
  if (!args.in_process && !args.coordinator) throw Error("travel serve needs --in-process or --coordinator ENDPOINT");
  const std::string token = args.token_file ? read_token(*args.token_file) : "";

  const Config config = command_config(args.config, {args.data, args.observations, args.map});
  const auto navigator = args.coordinator
                             ? std::make_unique<Navigator>(config, *args.coordinator,
                                                           net::resolve_security({}, args.security, {.connects = true}))
                             : std::make_unique<Navigator>(config);

  httplib::Server server;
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
  server.Post("/v1/navigate", [&navigator](const httplib::Request& request, httplib::Response& response) {
    Episode episode;
    try {
      episode = navigator->episode(parse_request(request.body));
    } catch (const BadNavigation& e) {
      return bad_request(response, e.field(), e.what());
    }
    try {
      nlohmann::json record = navigator->navigate(episode);
      if (record["error"].is_string()) return reply(response, 500, {{"error", record["error"]}, {"record", record}});
      reply(response, 200, record);
    } catch (const std::exception& e) {
      reply(response, 500, {{"error", e.what()}});
    }
  });
  server.set_exception_handler([](const httplib::Request&, httplib::Response& response, std::exception_ptr ep) {
    std::string what = "internal error";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    reply(response, 500, {{"error", what}});
  });

  const int bound = port == 0 ? server.bind_to_any_port(host) : (server.bind_to_port(host, port) ? port : -1);
  if (bound <= 0) throw Error("--http " + args.http + ": could not bind (in use, or not an address of this host)");
  raise_listen_backlog(bound);
  net::TerminationSignalWatcher signals([&server](int) { server.stop(); });
  std::cout << "listening http://" << host << ":" << bound << std::endl;
  spdlog::info("travel serve: {} on http://{}:{}", args.coordinator ? "services at " + *args.coordinator : "in-process",
               host, bound);
  server.listen_after_bind();
  return 0;
}

}  // namespace travel::cli
