// The Majordomo broker (common/net/broker.cpp) receiving multipart messages from two peers.
// One broker runs for the whole session on inproc:// with a 20 ms heartbeat, so expiry and
// deadline timers fire between inputs. An input is a sequence of messages, each
//   [peer byte: bit 0 picks peer-a or peer-b] [frame count byte, mod 16: batches of three] then per frame
//   [2-byte little-endian length][bytes]
// (the last frame takes what is left when its length runs past the end). After an input, each
// peer asks the broker's mmi.service and must get its answer within 10 s: a broker that stops
// answering, or crashes, is a finding. The broker may only log and count bad messages.
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "bench/fuzz/harness_support.hpp"
#include "common/net/broker.hpp"
#include "common/net/frames.hpp"

namespace {

using namespace travel;

struct Session {
  zmq::context_t context;
  std::unique_ptr<net::Broker> broker;
  std::thread thread;
  std::unique_ptr<zmq::socket_t> peers[2];
  uint64_t probes = 0;
};

Session* session = nullptr;

zmq::message_t frame(std::string_view bytes) { return zmq::message_t(bytes.data(), bytes.size()); }

// Sends mmi.service and reads until its answer arrives; everything else the broker sent is dropped.
void probe(zmq::socket_t& peer) {
  const std::string id = "probe-" + std::to_string(++session->probes);
  net::Frames ask;
  for (std::string_view piece : {std::string_view(""), net::mdp::kClientHeader, std::string_view("\x01", 1),
                                 net::mdp::kServiceDiscovery, std::string_view(id), std::string_view("0"),
                                 std::string_view("echo")})
    ask.push_back(frame(piece));
  TRAVEL_FUZZ_CHECK(net::try_send(peer, ask));
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < give_up) {
    zmq::pollitem_t item{peer.handle(), 0, ZMQ_POLLIN, 0};
    try {
      zmq::poll(&item, 1, std::chrono::milliseconds(100));
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;  // libFuzzer's timers interrupt system calls
    }
    while (auto message = net::try_receive(peer)) {
      if (message->size() == 6 && net::frame_view((*message)[4]) == id) return;
    }
  }
  std::fprintf(stderr, "fuzz check failed: the broker did not answer mmi.service within 10 s\n");
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::quiet_logs();
  session = new Session;
  net::BrokerOptions options;
  options.endpoint = "inproc://fuzz-broker";
  options.heartbeat.interval = std::chrono::milliseconds(20);
  options.heartbeat.liveness = 2;
  session->broker = std::make_unique<net::Broker>(session->context, options);
  session->thread = std::thread([] { session->broker->run(); });
  // The broker stops before static destructors run: its thread would otherwise log into a
  // logger being destroyed (one exit-time use-after-free seen after a 300 s run).
  std::atexit([] {
    session->broker->stop();
    if (session->thread.joinable()) session->thread.join();
  });
  const char* names[2] = {"peer-a", "peer-b"};
  for (int i = 0; i < 2; ++i) {
    session->peers[i] = std::make_unique<zmq::socket_t>(session->context, zmq::socket_type::dealer);
    session->peers[i]->set(zmq::sockopt::routing_id, names[i]);
    session->peers[i]->set(zmq::sockopt::linger, 0);
    session->peers[i]->connect(options.endpoint);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view input = fuzz::bytes(data, size);
  while (input.size() >= 2) {
    zmq::socket_t& peer = *session->peers[input[0] & 1];
    const int count = static_cast<uint8_t>(input[1]) % 16;
    input.remove_prefix(2);
    net::Frames message;
    for (int f = 0; f < count; ++f) {
      size_t length = 0;
      if (input.size() >= 2) {
        length = static_cast<uint8_t>(input[0]) | (static_cast<size_t>(static_cast<uint8_t>(input[1])) << 8);
        input.remove_prefix(2);
      }
      length = std::min(length, input.size());
      message.push_back(frame(input.substr(0, length)));
      input.remove_prefix(length);
    }
    if (!message.empty()) (void)net::try_send(peer, message);
  }
  probe(*session->peers[0]);
  probe(*session->peers[1]);
  return 0;
}
