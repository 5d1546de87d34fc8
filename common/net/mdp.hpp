#pragma once
// The Majordomo protocol as this project speaks it: MDP/0.1 worker commands (ZeroMQ RFC 7) with
// the MDP/0.2 headers, plus a request-id frame, a time-to-live frame and an ERROR command.
// Clients and workers are DEALER sockets connected to the broker's single ROUTER endpoint; the
// header frame tells the broker which of the two a peer is. Every frame list below is what the
// DEALER sends or receives (the broker's ROUTER sees the peer identity prepended).
//
// Client <-> broker
//   REQUEST   C->B  "" | MDPC02 | 0x01 | service | request-id | ttl-ms | body
//   REPLY     B->C  "" | MDPC02 | 0x02 | service | request-id | body
//   ERROR     B->C  "" | MDPC02 | 0x03 | service | request-id | travel.v1.Status
//   REQUESTS  C->B  "" | MDPC02 | 0x04 | service | ttl-ms | (request-id | body) x N
//   REPLIES   B->C  "" | MDPC02 | 0x05 | service | (0x02 or 0x03 | request-id | body) x N
//   HEARTBEAT B->C  "" | MDPC02 | 0x06 | (request-id) x N
// Worker <-> broker
//   READY      W->B  "" | MDPW02 | 0x01 | service [| batch [| concurrency]]
//   REQUEST    B->W  "" | MDPW02 | 0x02 | client-identity | request-id | body
//   REPLY      W->B  "" | MDPW02 | 0x03 | client-identity | request-id | body
//   HEARTBEAT  both  "" | MDPW02 | 0x04 [| progress]   (progress: W->B only)
//   DISCONNECT both  "" | MDPW02 | 0x05
//   ERROR      W->B  "" | MDPW02 | 0x06 | client-identity | request-id | travel.v1.Status
//   REQUESTS   B->W  "" | MDPW02 | 0x07 | (client-identity | request-id | body) x N
//   REPLIES    W->B  "" | MDPW02 | 0x08 | (0x03 or 0x06 | client-identity | request-id | body) x N
//
// request-id is chosen by the client, kept when the client sends a request again, and returned
// verbatim; the broker compares it only to recognise a request it already holds (a copy still
// queued is replaced, one a worker holds is left to that worker). ttl-ms is the request's end-to-end
// deadline, relative so that clocks need not agree, as decimal ASCII ("0": none): queueing is not
// failure, so by default a request waits for as long as a live worker of its service may take it.
// The broker owns delivery: it keeps what each worker holds and gives it to another worker when
// that one dies (no heartbeat for liveness x interval) or stalls (its heartbeats carry a progress
// count that stops moving while it holds requests); a request whose worker was lost more than the
// allowed number of times, or whose service has had no worker for a while, fails with UNAVAILABLE.
// Every interval the broker tells each client which of its requests it holds (client HEARTBEAT);
// a client sends again only a request the broker has not mentioned for its timeout (a broker
// restarted, a message lost).
// Batches: REQUESTS carries N >= 1 requests in one message, each queued and answered on its own
// (its own deadline, worker, reply and redelivery), so batching saves messages, not semantics. A
// worker whose READY names a batch above 1 may get up to that many queued requests in one REQUESTS,
// which it answers with one REPLIES; the broker splits a service's queue over its workers
// (ceil(queued / workers) each) so a batch never takes work an idle worker could do. A worker whose
// READY names a concurrency above 1 holds up to that many REQUEST/REQUESTS messages at once and
// answers each when it is done (a model-backed worker keeping its model busy).
// A peer that hears nothing from the other side for liveness x interval considers it dead.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string_view>

namespace travel::net::mdp {

inline constexpr std::string_view kClientHeader = "MDPC02";
inline constexpr std::string_view kWorkerHeader = "MDPW02";

enum class ClientCommand : std::uint8_t {
  kRequest = 0x01,
  kReply = 0x02,
  kError = 0x03,
  kRequests = 0x04,
  kReplies = 0x05,
  kHeartbeat = 0x06,
};

enum class WorkerCommand : std::uint8_t {
  kReady = 0x01,
  kRequest = 0x02,
  kReply = 0x03,
  kHeartbeat = 0x04,
  kDisconnect = 0x05,
  kError = 0x06,
  kRequests = 0x07,
  kReplies = 0x08,
};

// Frames each message carries, counted from the empty delimiter as the DEALER sees them.
inline constexpr std::size_t kClientRequestFrames = 7;
inline constexpr std::size_t kClientReplyFrames = 6;
inline constexpr std::size_t kWorkerReadyFrames = 4;
inline constexpr std::size_t kWorkerRequestFrames = 6;
inline constexpr std::size_t kWorkerReplyFrames = 6;
inline constexpr std::size_t kWorkerSignalFrames = 3;  // HEARTBEAT, DISCONNECT
// Batches: the frames before the first item, and per item.
inline constexpr std::size_t kClientRequestsHeadFrames = 5;
inline constexpr std::size_t kClientRequestsItemFrames = 2;
inline constexpr std::size_t kClientRepliesHeadFrames = 4;
inline constexpr std::size_t kClientRepliesItemFrames = 3;
inline constexpr std::size_t kWorkerRequestsItemFrames = 3;  // after "" | MDPW02 | 0x07
inline constexpr std::size_t kWorkerRepliesItemFrames = 4;   // after "" | MDPW02 | 0x08
// The most requests a worker may ask for at once, and a client put into one message.
inline constexpr std::size_t kMaxBatch = 1024;

using Clock = std::chrono::steady_clock;

inline constexpr std::chrono::milliseconds kDefaultHeartbeatInterval{2500};
inline constexpr int kDefaultHeartbeatLiveness = 3;
inline constexpr std::int64_t kDefaultMaxMessageSize = 64LL * 1024 * 1024;

// The broker answers a request for this service itself: body = a service name, reply body =
// "200" when a worker of that service is registered, "404" otherwise.
inline constexpr std::string_view kServiceDiscovery = "mmi.service";
// Likewise: body = a service name, reply body = "<capacity> <queue limit>", the requests its
// registered workers take at once (batch x concurrency, summed) and how many may wait queued.
inline constexpr std::string_view kServiceCapacity = "mmi.capacity";

struct Heartbeat {
  std::chrono::milliseconds interval = kDefaultHeartbeatInterval;
  int liveness = kDefaultHeartbeatLiveness;

  // How long a peer may stay silent before it is considered dead.
  [[nodiscard]] std::chrono::milliseconds expiry() const { return interval * liveness; }
};

// Poll timeout that wakes the loop when the next heartbeat (or other timed event) is due.
[[nodiscard]] inline std::chrono::milliseconds poll_timeout_until(Clock::time_point due,
                                                                  Clock::time_point now) {
  auto remaining = std::chrono::ceil<std::chrono::milliseconds>(due - now);
  return std::max(remaining, std::chrono::milliseconds{0});
}

[[nodiscard]] std::string_view to_string(ClientCommand command);
[[nodiscard]] std::string_view to_string(WorkerCommand command);

}  // namespace travel::net::mdp
