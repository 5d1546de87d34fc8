#pragma once
// The ZAP handler (RFC 27) of a CURVE server process: binds inproc://zeromq.zap.01 on the
// process's context and answers every handshake of that context's CURVE server sockets from a
// thread of its own. A CURVE client is accepted only when its public key is in the allow-list
// file; each refusal is one warn line naming the peer's address and key. The file is read again
// when its modification time changes, so keys are added or revoked without a restart (a file
// that no longer parses keeps the previous list, with an error logged). NULL (plain) handshakes
// are accepted: plain sockets are only allowed on loopback and ipc:// (see curve.hpp).
#include <filesystem>
#include <memory>
#include <string>

#include <zmq.hpp>

namespace travel::net {

class ZapAuthenticator {
 public:
  // Throws travel::Error when the allow-list cannot be read or the ZAP endpoint is taken.
  // `owner` names the process in the log ("broker", "coordinator").
  ZapAuthenticator(zmq::context_t& context, std::filesystem::path allow_list, std::string owner);
  ~ZapAuthenticator();  // stops the thread; destroy it after the sockets it serves
  ZapAuthenticator(const ZapAuthenticator&) = delete;
  ZapAuthenticator& operator=(const ZapAuthenticator&) = delete;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace travel::net
