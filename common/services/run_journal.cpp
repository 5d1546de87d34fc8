#include "common/services/run_journal.hpp"

#include <cctype>
#include <map>
#include <utility>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace travel::services {

namespace {

constexpr const char* kJournalKind = "travel-coordinator";

// A run id as a file name: characters other than letters, digits, '.', '-' and '_' become '_'.
std::string file_safe(const std::string& id) {
  std::string out = id;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') c = '_';
  if (out.empty() || out[0] == '.') out.insert(out.begin(), '_');
  return out;
}

nlohmann::json header(const v1::RunOptions& options) {
  return {{"journal", kJournalKind},
          {"version", 1},
          {"run_id", options.run_id()},
          {"out_dir", options.out_dir()},
          {"split", options.split()}};
}

}  // namespace

std::filesystem::path journal_dir_of(const Config& config) {
  if (!config.services.journal_dir.empty()) return config.services.journal_dir;
  return config.cache_dir / "journals";
}

std::filesystem::path journal_file(const std::filesystem::path& journal_dir, const std::string& run_id,
                                   const std::string& keeper) {
  return journal_dir / (file_safe(run_id) + "." + keeper + ".journal");
}

bool RunJournal::same_run(const std::filesystem::path& file, const v1::RunOptions& options) {
  bool same = false, first = true;
  AppendLog::scan(file, [&](std::string_view line, uint64_t) {
    if (!first) return;
    first = false;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    same = j.is_object() && j.value("journal", "") == kJournalKind && j.value("run_id", "") == options.run_id() &&
           j.value("out_dir", "") == options.out_dir();
  });
  return same;
}

RunJournal::RunJournal(std::filesystem::path file, const v1::RunOptions& options)
    : resumed_(same_run(file, options)), log_(file, !resumed_) {
  if (!resumed_) {
    log_.append(header(options).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  std::map<uint64_t, FinishedEpisode> last;
  bool first = true;
  AppendLog::scan(file, [&](std::string_view line, uint64_t offset) {
    if (std::exchange(first, false)) return;  // the header
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("done") || !j["done"].is_number_unsigned() || !j.value("id", nlohmann::json()).is_string()) {
      spdlog::warn("journal {}: the record at byte {} is unreadable: skipped", file.string(), offset);
      return;
    }
    const uint64_t sequence = j["done"].get<uint64_t>();
    last[sequence] = FinishedEpisode{sequence, j["id"].get<std::string>(), j.value("error", "")};
  });
  finished_.reserve(last.size());
  for (auto& [sequence, episode] : last) finished_.push_back(std::move(episode));
}

void RunJournal::write(const FinishedEpisode& episode) {
  log_.write(nlohmann::json{{"done", episode.sequence}, {"id", episode.episode_id}, {"error", episode.error}}.dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace));
}

}  // namespace travel::services
