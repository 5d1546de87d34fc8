#include "common/model_client/reply_cache.hpp"

#include <chrono>
#include <cstdio>
#include <thread>

#include "common/core/error.hpp"

namespace travel::model {

namespace {

constexpr int kBusyTimeoutMs = 10000;

class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::filesystem::path& file) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK)
      throw Error("model cache " + file.string() + ": " + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void bind(const CacheKey& key) {
    int i = 1;
    for (const std::string* field : {&key.backend, &key.model, &key.prompt, &key.image_hash})
      sqlite3_bind_text(stmt_, i++, field->data(), static_cast<int>(field->size()), SQLITE_STATIC);
  }
  sqlite3_stmt* get() const { return stmt_; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace

ReplyCache::ReplyCache(const std::filesystem::path& file) : file_(file) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr) !=
      SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw Error("could not open the model cache " + file.string() + ": " + why + " (is the directory writable?)");
  }
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  const char* schema =
      "PRAGMA journal_mode=WAL;"
      "PRAGMA synchronous=NORMAL;"
      "CREATE TABLE IF NOT EXISTS replies ("
      "  backend TEXT NOT NULL, model TEXT NOT NULL, prompt TEXT NOT NULL, image_hash TEXT NOT NULL,"
      "  reply TEXT NOT NULL, stored_at INTEGER NOT NULL,"
      "  PRIMARY KEY (backend, model, prompt, image_hash));";
  // Processes that open a new file at the same moment (the workers of a fresh host) can be told
  // "database is locked" at once while one of them switches it to WAL, whatever the busy
  // timeout: they try again until the timeout has passed.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(kBusyTimeoutMs);
  for (;;) {
    char* message = nullptr;
    const int code = sqlite3_exec(db_, schema, nullptr, nullptr, &message);
    if (code == SQLITE_OK) break;
    const std::string why = message ? message : "unknown error";
    sqlite3_free(message);
    const bool contended = (code & 0xff) == SQLITE_BUSY || (code & 0xff) == SQLITE_LOCKED;
    if (!contended || std::chrono::steady_clock::now() >= give_up) {
      sqlite3_close(db_);
      throw Error("could not prepare the model cache " + file.string() + ": " + why);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

ReplyCache::~ReplyCache() { sqlite3_close(db_); }

std::optional<std::string> ReplyCache::find(const CacheKey& key) const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT reply FROM replies WHERE backend=?1 AND model=?2 AND prompt=?3 AND image_hash=?4", file_);
  s.bind(key);
  const int rc = sqlite3_step(s.get());
  if (rc == SQLITE_ROW)
    return std::string(reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 0)), sqlite3_column_bytes(s.get(), 0));
  if (rc != SQLITE_DONE) throw Error("model cache " + file_.string() + ": " + sqlite3_errmsg(db_));
  return std::nullopt;
}

void ReplyCache::store(const CacheKey& key, const std::string& reply) const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "INSERT OR REPLACE INTO replies VALUES (?1, ?2, ?3, ?4, ?5, ?6)", file_);
  s.bind(key);
  sqlite3_bind_text(s.get(), 5, reply.data(), static_cast<int>(reply.size()), SQLITE_STATIC);
  const auto now = std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch());
  sqlite3_bind_int64(s.get(), 6, now.count());
  if (sqlite3_step(s.get()) != SQLITE_DONE) throw Error("model cache " + file_.string() + ": " + sqlite3_errmsg(db_));
}

}  // namespace travel::model
