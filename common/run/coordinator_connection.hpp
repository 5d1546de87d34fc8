#pragma once
// A client's DEALER socket to the coordinator, and a monitor of its connection: a coordinator
// that is restarted shows as a disconnect followed by a connect (ZeroMQ reconnects by itself;
// ZMTP heartbeats notice a peer that vanished without closing the connection). A handshake the
// coordinator refused (CURVE against plain, or a key not on its allow-list) throws at once:
// waiting would only end in a silence that names neither. Used from one thread; wake() from any.
#include <chrono>
#include <optional>
#include <string>

#include <zmq.hpp>

#include "common/net/curve.hpp"
#include "common/net/wakeup_pipe.hpp"
#include "travel/v1/run.pb.h"

namespace travel {

class CoordinatorConnection {
 public:
  using Clock = std::chrono::steady_clock;
  struct Event {
    std::optional<v1::CoordinatorMessage> message;
    bool reconnected = false;     // connected again after a disconnect
    Clock::time_point lost_at{};  // with reconnected: when the connection was lost
  };

  // `send_timeout`: how long a message may wait to be taken by the socket.
  CoordinatorConnection(const std::string& endpoint, std::chrono::milliseconds send_timeout,
                        const net::CurveSecurity& security);

  void send(const v1::ClientMessage& message);
  // The next message or reconnection; nullopt when neither came by `deadline`, or wake() was called.
  std::optional<Event> next(Clock::time_point deadline);
  void wake() noexcept { wakeup_.notify(); }

  const std::string& endpoint() const { return endpoint_; }

 private:
  bool connection_changed();

  std::string endpoint_;
  std::chrono::milliseconds send_timeout_;
  net::CurveSecurity security_;
  zmq::context_t context_{1};
  zmq::socket_t socket_;
  zmq::socket_t monitor_;
  net::WakeupPipe wakeup_;
  bool disconnected_ = false;
  Clock::time_point disconnected_at_{};
};

}  // namespace travel
