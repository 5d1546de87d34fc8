#pragma once
// CURVE, ZeroMQ's encryption and authentication (RFC 26), for every endpoint that leaves the
// host. A process that binds (broker, coordinator) is a CURVE server with its key pair and an
// allow-list of the public keys it accepts (checked by a ZapAuthenticator in that process); a
// process that connects uses its own key pair and the server's public key. Without keys a
// socket is plain, and plain is allowed only on loopback tcp (127.0.0.0/8, ::1, localhost),
// ipc:// and inproc://: anything else throws before the socket binds or connects.
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include <zmq.hpp>

namespace travel::net {

struct CurveKeyPair {
  std::string public_key;  // Z85, 40 characters
  std::string secret_key;  // Z85, 40 characters
};

struct CurveSecurity {
  std::optional<CurveKeyPair> keys;  // this process's key pair; none: plain sockets
  std::string server_public_key;     // Z85; for sockets that connect
  std::filesystem::path allow_list;  // for sockets that bind: one accepted public key a line

  [[nodiscard]] bool enabled() const { return keys.has_value(); }
};

// The files named in the config or on the command line; an empty path is "not given".
struct CurveFiles {
  std::filesystem::path secret_key;         // PREFIX.key of `travel keygen`
  std::filesystem::path server_public_key;  // the server's PREFIX.pub
  std::filesystem::path allow_list;
};

// Reads the files (throws travel::Error naming the file at fault). No secret key: plain, and
// naming a server key or allow-list without one is an error rather than silently plain.
CurveSecurity load_curve_security(const CurveFiles& files);

// zmq_has("curve"); require_curve() throws a clear error when this libzmq lacks it.
bool curve_available();
void require_curve();

CurveKeyPair generate_curve_key_pair();
// Writes PREFIX.key (the secret key, mode 0600) and PREFIX.pub; refuses to overwrite.
void write_curve_key_pair(const std::filesystem::path& prefix, const CurveKeyPair& keys);
// A key file: one Z85 key on its first non-comment line. Comments are lines whose first word
// starts with '#' and is not a key (Z85 uses '#'), or follow a key after whitespace.
CurveKeyPair read_curve_secret_key_file(const std::filesystem::path& file);  // derives the public key
std::string read_curve_public_key_file(const std::filesystem::path& file);
// One Z85 public key a line; blank lines and comments as in key files are skipped.
std::set<std::string> read_curve_allow_list(const std::filesystem::path& file);
bool is_z85_key(std::string_view text);
std::string z85_encode_key(std::string_view binary_key);  // 32 bytes -> 40 characters

// True for ipc://, inproc:// and tcp:// on 127.0.0.0/8, [::1] or localhost.
bool is_loopback_endpoint(std::string_view endpoint);

// Throws unless `security` is enabled or `endpoint` stays on this host (the plain-tcp rule).
void require_curve_off_loopback(const CurveSecurity& security, const std::string& endpoint, std::string_view role,
                                bool binds);

// Call before bind / connect. `role` names the socket in errors ("broker", "coordinator").
void secure_server_socket(zmq::socket_t& socket, const CurveSecurity& security, const std::string& endpoint,
                          std::string_view role);
void secure_client_socket(zmq::socket_t& socket, const CurveSecurity& security, const std::string& endpoint,
                          std::string_view role);

// The ZAP domain the servers' sockets use (and their authenticators log).
inline constexpr const char* kZapDomain = "travel";

}  // namespace travel::net
