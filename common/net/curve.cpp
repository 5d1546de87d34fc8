#include "common/net/curve.hpp"

#include <arpa/inet.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "common/core/error.hpp"

namespace travel::net {
namespace {

constexpr std::size_t kZ85KeyLength = 40;
constexpr std::size_t kBinaryKeyLength = 32;

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return std::string(text.substr(first, last - first + 1));
}

// A key line is a Z85 key, optionally followed by whitespace and a `#` comment. Z85 itself
// uses '#', so a line is a comment only when its first word is not a key and starts with '#'.
// Returns the key, "" for a blank or comment line, nullopt for anything else.
std::optional<std::string> key_of_line(std::string_view line) {
  const std::string text = trim(line);
  if (text.empty()) return std::string();
  const auto space = text.find_first_of(" \t");
  const std::string first = text.substr(0, space);
  if (is_z85_key(first)) {
    const std::string rest = space == std::string::npos ? std::string() : trim(text.substr(space));
    if (rest.empty() || rest.front() == '#') return first;
    return std::nullopt;
  }
  if (first.front() == '#') return std::string();
  return std::nullopt;
}

std::string read_single_key(const std::filesystem::path& file, std::string_view what) {
  std::ifstream in(file);
  if (!in) throw Error("cannot read " + std::string(what) + " file " + file.string() + ": " + std::strerror(errno));
  std::string line;
  while (std::getline(in, line)) {
    const auto key = key_of_line(line);
    if (!key)
      throw Error(file.string() + ": not a Z85 CURVE key (40 characters; write one with `travel keygen --out PREFIX`)");
    if (!key->empty()) return *key;
  }
  throw Error(file.string() + ": no key in the file (write one with `travel keygen --out PREFIX`)");
}

void set_key(zmq::socket_t& socket, int option, const std::string& z85, std::string_view what) {
  // A 41-byte value is a Z85 key with its terminating NUL (zmq_setsockopt(3)).
  if (zmq_setsockopt(socket.handle(), option, z85.c_str(), z85.size() + 1) != 0)
    throw Error("cannot set the CURVE " + std::string(what) + ": " + zmq_strerror(zmq_errno()));
}

std::string host_of_tcp_endpoint(std::string_view endpoint) {
  std::string_view rest = endpoint.substr(6);  // after "tcp://"
  if (const auto semicolon = rest.find(';'); semicolon != std::string_view::npos) rest = rest.substr(semicolon + 1);
  if (!rest.empty() && rest.front() == '[') {
    const auto close = rest.find(']');
    return close == std::string_view::npos ? std::string(rest) : std::string(rest.substr(1, close - 1));
  }
  const auto colon = rest.rfind(':');
  return std::string(colon == std::string_view::npos ? rest : rest.substr(0, colon));
}

[[noreturn]] void refuse_plain(const std::string& endpoint, std::string_view role, std::string_view keys) {
  throw Error(std::string(role) + ": refusing plain tcp on " + endpoint +
              ", which leaves loopback (plain tcp is only for 127.0.0.0/8, ::1, localhost; or use ipc://). Configure "
              "CURVE: services.security." + std::string(keys) + " in the config or the matching flags (keys from `travel keygen`)");
}

}  // namespace

bool curve_available() { return zmq_has("curve") != 0; }

void require_curve() {
  if (!curve_available())
    throw Error("this libzmq was built without CURVE (zmq_has(\"curve\") is false): install a libzmq with libsodium "
                "(Debian's libzmq5 has it) to use services.security");
}

bool is_z85_key(std::string_view text) {
  if (text.size() != kZ85KeyLength) return false;
  std::uint8_t binary[kBinaryKeyLength];
  const std::string copy(text);
  return zmq_z85_decode(binary, copy.c_str()) != nullptr;
}

std::string z85_encode_key(std::string_view binary_key) {
  if (binary_key.size() != kBinaryKeyLength) return "<" + std::to_string(binary_key.size()) + "-byte key>";
  char text[kZ85KeyLength + 1];
  zmq_z85_encode(text, reinterpret_cast<const std::uint8_t*>(binary_key.data()), kBinaryKeyLength);
  return text;
}

CurveKeyPair generate_curve_key_pair() {
  require_curve();
  char public_key[kZ85KeyLength + 1], secret_key[kZ85KeyLength + 1];
  if (zmq_curve_keypair(public_key, secret_key) != 0)
    throw Error(std::string("zmq_curve_keypair failed: ") + zmq_strerror(zmq_errno()));
  return {public_key, secret_key};
}

void write_curve_key_pair(const std::filesystem::path& prefix, const CurveKeyPair& keys) {
  const std::filesystem::path secret = prefix.string() + ".key", pub = prefix.string() + ".pub";
  for (const auto& file : {secret, pub})
    if (std::filesystem::exists(file)) throw Error(file.string() + " exists already; not overwriting a key");
  if (prefix.has_parent_path()) std::filesystem::create_directories(prefix.parent_path());
  {
    // Created 0600 from the start, so the secret is never readable by others, not even briefly.
    const mode_t old_mask = ::umask(077);
    std::ofstream out(secret);
    ::umask(old_mask);
    if (!out) throw Error("cannot write " + secret.string() + ": " + std::strerror(errno));
    out << "# CURVE secret key (Z85); keep it private\n" << keys.secret_key << "\n";
    if (!out.flush()) throw Error("cannot write " + secret.string());
  }
  std::filesystem::permissions(secret, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write,
                               std::filesystem::perm_options::replace);
  std::ofstream out(pub);
  if (!out) throw Error("cannot write " + pub.string() + ": " + std::strerror(errno));
  out << "# CURVE public key (Z85); add it to the servers' allow-list\n" << keys.public_key << "\n";
  if (!out.flush()) throw Error("cannot write " + pub.string());
}

CurveKeyPair read_curve_secret_key_file(const std::filesystem::path& file) {
  require_curve();
  CurveKeyPair keys;
  keys.secret_key = read_single_key(file, "CURVE secret key");
  char public_key[kZ85KeyLength + 1];
  if (zmq_curve_public(public_key, keys.secret_key.c_str()) != 0)
    throw Error(file.string() + ": cannot derive the public key: " + zmq_strerror(zmq_errno()));
  keys.public_key = public_key;
  return keys;
}

std::string read_curve_public_key_file(const std::filesystem::path& file) {
  return read_single_key(file, "CURVE public key");
}

std::set<std::string> read_curve_allow_list(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error("cannot read the CURVE allow-list " + file.string() + ": " + std::strerror(errno));
  std::set<std::string> keys;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto key = key_of_line(line);
    if (!key) throw Error(file.string() + ":" + std::to_string(number) + ": not a Z85 CURVE public key (40 characters)");
    if (!key->empty()) keys.insert(*key);
  }
  return keys;
}

CurveSecurity load_curve_security(const CurveFiles& files) {
  CurveSecurity security;
  if (files.secret_key.empty()) {
    if (!files.server_public_key.empty() || !files.allow_list.empty())
      throw Error("services.security: server_public_key / allow_list given without secret_key; CURVE needs this "
                  "process's own key pair too (`travel keygen --out PREFIX`, then secret_key: PREFIX.key)");
    return security;
  }
  security.keys = read_curve_secret_key_file(files.secret_key);
  if (!files.server_public_key.empty()) security.server_public_key = read_curve_public_key_file(files.server_public_key);
  if (!files.allow_list.empty()) {
    read_curve_allow_list(files.allow_list);  // fail now, not at the first handshake
    security.allow_list = files.allow_list;
  }
  return security;
}

bool is_loopback_endpoint(std::string_view endpoint) {
  if (endpoint.rfind("ipc://", 0) == 0 || endpoint.rfind("inproc://", 0) == 0) return true;
  if (endpoint.rfind("tcp://", 0) != 0) return false;
  const std::string host = host_of_tcp_endpoint(endpoint);
  if (host == "localhost" || host == "::1") return true;
  in_addr v4{};
  if (::inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (::inet_pton(AF_INET6, host.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;  // "*", an interface name, a host name: may leave the host
}

void require_curve_off_loopback(const CurveSecurity& security, const std::string& endpoint, std::string_view role,
                                bool binds) {
  if (!security.enabled() && !is_loopback_endpoint(endpoint))
    refuse_plain(endpoint, role, binds ? "{secret_key, allow_list}" : "{secret_key, server_public_key}");
}

void secure_server_socket(zmq::socket_t& socket, const CurveSecurity& security, const std::string& endpoint,
                          std::string_view role) {
  require_curve_off_loopback(security, endpoint, role, true);
  if (!security.enabled()) return;
  require_curve();
  if (security.allow_list.empty())
    throw Error(std::string(role) + ": a CURVE server on " + endpoint +
                " needs services.security.allow_list (the public keys it accepts)");
  socket.set(zmq::sockopt::curve_server, 1);
  set_key(socket, ZMQ_CURVE_SECRETKEY, security.keys->secret_key, "secret key");
  socket.set(zmq::sockopt::zap_domain, kZapDomain);
}

void secure_client_socket(zmq::socket_t& socket, const CurveSecurity& security, const std::string& endpoint,
                          std::string_view role) {
  require_curve_off_loopback(security, endpoint, role, false);
  if (!security.enabled()) return;
  require_curve();
  if (security.server_public_key.empty())
    throw Error(std::string(role) + ": CURVE to " + endpoint +
                " needs services.security.server_public_key (the broker's / coordinator's PREFIX.pub)");
  set_key(socket, ZMQ_CURVE_SERVERKEY, security.server_public_key, "server public key");
  set_key(socket, ZMQ_CURVE_PUBLICKEY, security.keys->public_key, "public key");
  set_key(socket, ZMQ_CURVE_SECRETKEY, security.keys->secret_key, "secret key");
}

}  // namespace travel::net
