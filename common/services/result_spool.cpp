#include "common/services/result_spool.hpp"

#include <fstream>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "common/core/error.hpp"
#include "common/model_client/base64.hpp"
#include "common/services/run_journal.hpp"

namespace travel::services {

namespace {

constexpr const char* kJournalKind = "travel-evaluator";

std::string dump(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

}  // namespace

bool ResultSpool::same_run(const std::filesystem::path& file, const std::string& run_id) {
  std::ifstream in(file, std::ios::binary);
  std::string first;
  if (!in || !std::getline(in, first) || in.eof()) return false;
  const auto j = nlohmann::json::parse(first, nullptr, false);
  return j.is_object() && j.value("journal", "") == kJournalKind && j.value("run_id", "") == run_id;
}

ResultSpool::ResultSpool(const std::filesystem::path& journal_dir, const std::string& run_id)
    : resumed_(same_run(journal_file(journal_dir, run_id, "evaluator"), run_id)),
      log_(journal_file(journal_dir, run_id, "evaluator"), !resumed_) {
  if (!resumed_) {
    log_.append(dump({{"journal", kJournalKind}, {"version", 1}, {"run_id", run_id}}));
    end_ = AppendLog::scan(log_.file(), [](std::string_view, uint64_t) {});
    return;
  }
  bool first = true;
  end_ = AppendLog::scan(log_.file(), [&](std::string_view line, uint64_t offset) {
    if (std::exchange(first, false)) return;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("seq") || !j["seq"].is_number_unsigned()) {
      spdlog::warn("journal {}: the record at byte {} is unreadable: skipped", log_.file().string(), offset);
      return;
    }
    offsets_[j["seq"].get<uint64_t>()] = offset;
  });
}

void ResultSpool::append(const v1::EpisodeResult& result) {
  write(result);
  sync();
}

void ResultSpool::write(const v1::EpisodeResult& result) {
  const std::string line = dump({{"seq", result.sequence()},
                                 {"id", result.episode().id()},
                                 {"result", model::base64_encode(result.SerializeAsString())}});
  log_.write(line);
  offsets_[result.sequence()] = end_;
  end_ += line.size() + 1;
}

v1::EpisodeResult ResultSpool::read_at(std::ifstream& in, uint64_t sequence, uint64_t offset) const {
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  std::string line;
  if (!std::getline(in, line))
    throw Error("could not read the result of sequence " + std::to_string(sequence) + " back from " +
                log_.file().string());
  const auto j = nlohmann::json::parse(line, nullptr, false);
  const auto bytes = j.is_object() && j.value("result", nlohmann::json()).is_string()
                         ? model::base64_decode(j["result"].get<std::string>())
                         : std::nullopt;
  v1::EpisodeResult result;
  if (!bytes || !result.ParseFromString(*bytes))
    throw Error("the result of sequence " + std::to_string(sequence) + " in " + log_.file().string() + " (byte " +
                std::to_string(offset) + ") is unreadable");
  return result;
}

void ResultSpool::for_each(const std::function<void(v1::EpisodeResult&&)>& visit) const {
  std::ifstream in(log_.file(), std::ios::binary);
  for (const auto& [sequence, offset] : offsets_) visit(read_at(in, sequence, offset));
}

std::optional<v1::EpisodeResult> ResultSpool::read(uint64_t sequence) const {
  const auto found = offsets_.find(sequence);
  if (found == offsets_.end()) return std::nullopt;
  std::ifstream in(log_.file(), std::ios::binary);
  return read_at(in, sequence, found->second);
}

}  // namespace travel::services
