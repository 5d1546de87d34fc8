#include "common/model_client/connection_pool.hpp"

#include <curl/curl.h>

namespace travel::model {

ConnectionPool::~ConnectionPool() {
  for (CURL* handle : idle_) curl_easy_cleanup(handle);
}

CURL* ConnectionPool::take() {
  {
    std::lock_guard lock(mutex_);
    if (!idle_.empty()) {
      CURL* handle = idle_.back();
      idle_.pop_back();
      curl_easy_reset(handle);  // options only: the live connection stays
      return handle;
    }
  }
  return curl_easy_init();
}

void ConnectionPool::give_back(CURL* handle, bool healthy) {
  if (!handle) return;
  if (!healthy) {
    curl_easy_cleanup(handle);
    return;
  }
  std::lock_guard lock(mutex_);
  idle_.push_back(handle);
}

}  // namespace travel::model
