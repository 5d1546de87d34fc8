#include "common/eval/run_files.hpp"

#include "common/core/error.hpp"

namespace travel {

namespace {

std::ofstream open_for_writing(const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("could not write " + file.string() + ": is the output directory writable?");
  return out;
}

void write_whole(const std::filesystem::path& file, const std::string& text) {
  auto out = open_for_writing(file);
  out << text;
  out.flush();
  if (!out) throw Error("could not write " + file.string() + ": disk full?");
}

void complete(std::ofstream& out, const std::filesystem::path& file) {
  out.flush();
  if (!out) throw Error("could not write " + file.string() + ".partial: disk full?");
  out.close();
  std::error_code ec;
  std::filesystem::rename(file.string() + ".partial", file, ec);
  if (ec) throw Error("could not move " + file.string() + ".partial to " + file.filename().string() + ": " + ec.message());
}

}  // namespace

RunFiles::RunFiles(std::filesystem::path out_dir) : dir_(std::move(out_dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw Error("could not create output directory " + dir_.string() + ": " + ec.message());
  episodes_ = open_for_writing(dir_ / "episodes.jsonl.partial");
  predictions_ = open_for_writing(dir_ / "predictions.json.partial");
  predictions_ << "[";
}

void RunFiles::add(RunRecord record) {
  if (record.sequence < next_ || waiting_.count(record.sequence)) return;
  ++added_;
  const uint64_t sequence = record.sequence;
  waiting_.emplace(sequence, std::move(record));
  write_ready();
}

void RunFiles::write_ready() {
  for (auto it = waiting_.begin(); it != waiting_.end() && it->first == next_; it = waiting_.erase(it), ++next_) {
    episodes_ << it->second.line << '\n';
    predictions_ << (written_++ > 0 ? ",\n " : "\n ") << it->second.prediction;
  }
}

void RunFiles::finish(const nlohmann::json& summary, const std::string& summary_md) {
  for (const auto& [sequence, record] : waiting_) {  // past a gap: in order all the same
    episodes_ << record.line << '\n';
    predictions_ << (written_++ > 0 ? ",\n " : "\n ") << record.prediction;
  }
  waiting_.clear();
  predictions_ << "\n]\n";
  complete(episodes_, dir_ / "episodes.jsonl");
  complete(predictions_, dir_ / "predictions.json");
  write_whole(dir_ / "summary.json", summary.dump(2) + "\n");
  write_whole(dir_ / "summary.md", summary_md);
}

}  // namespace travel
