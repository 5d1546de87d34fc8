#pragma once
// libcurl handles kept between requests to one model server: each handle keeps its connection
// (HTTP keep-alive; HTTP/2 where the server offers it over TLS), so a run opens about as many
// connections as it has calls in flight instead of one per request (a TLS handshake each).
#include <mutex>
#include <vector>

typedef void CURL;

namespace travel::model {

class ConnectionPool {
 public:
  ConnectionPool() = default;
  ConnectionPool(const ConnectionPool&) = delete;
  ConnectionPool& operator=(const ConnectionPool&) = delete;
  ~ConnectionPool();

  // An idle handle with its options reset (its connection kept), or a new one; nullptr when
  // libcurl cannot make one.
  CURL* take();
  // Back for the next request; `healthy` false (a transfer error) closes it instead.
  void give_back(CURL* handle, bool healthy);

 private:
  std::mutex mutex_;
  std::vector<CURL*> idle_;
};

}  // namespace travel::model
