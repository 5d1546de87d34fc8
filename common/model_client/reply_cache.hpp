#pragma once
// A persistent cache of model replies in one SQLite file, shared by every process on a host
// (WAL journal, busy timeout): a repeated evaluation asks the servers nothing. Keyed by
// (backend, model, prompt, image content hash); `model` should carry every sampling setting
// that changes the reply.
#include <sqlite3.h>

#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace travel::model {

struct CacheKey {
  std::string backend;     // "llm-landmarks", "vlm-grounding", ...
  std::string model;       // model name and sampling settings
  std::string prompt;      // the request's text, images as placeholders
  std::string image_hash;  // content_hash of the request's images, "" for none
};

class ReplyCache {
 public:
  // Opens or creates the file (and its directory). Throws travel::Error naming the file.
  explicit ReplyCache(const std::filesystem::path& file);
  ~ReplyCache();
  ReplyCache(const ReplyCache&) = delete;
  ReplyCache& operator=(const ReplyCache&) = delete;

  std::optional<std::string> find(const CacheKey& key) const;
  // Replaces any reply stored under the key.
  void store(const CacheKey& key, const std::string& reply) const;
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  mutable std::mutex mutex_;
};

}  // namespace travel::model
