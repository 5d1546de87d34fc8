#pragma once
// Where `travel serve --http HOST:PORT` listens: the address parsed, whether it is loopback, and
// the listening socket's backlog raised.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <exception>
#include <filesystem>
#include <string>
#include <utility>

#include "common/core/error.hpp"

namespace travel::cli {

// HOST (brackets of an IPv6 address removed) and PORT (0-65535) of --http; throws Error otherwise.
inline std::pair<std::string, int> parse_listen_address(const std::string& http) {
  const auto colon = http.rfind(':');
  if (colon == std::string::npos || colon == 0) throw Error("--http " + http + " is not HOST:PORT");
  std::string host = http.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);  // [::1]
  const std::string port_text = http.substr(colon + 1);
  if (port_text.empty() || port_text.size() > 5 || port_text.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(port_text) > 65535)
    throw Error("--http " + http + ": the port must be a number 0-65535");
  return {host, std::stoi(port_text)};
}

inline bool is_loopback(const std::string& host) { return host == "127.0.0.1" || host == "localhost" || host == "::1"; }

// Debian's compiled cpp-httplib listens with a backlog of 5: a burst of clients overflows it,
// and some connections are reset. Linux lets listen() be called again on the listening socket
// (found among this process's descriptors by its port) to raise it.
inline void raise_listen_backlog(int port) {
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

}  // namespace travel::cli
