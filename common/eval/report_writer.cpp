#include "common/eval/report_writer.hpp"

#include <fstream>

#include "common/core/error.hpp"
#include "common/eval/result_json.hpp"

namespace travel {

namespace {

std::ofstream open_for_writing(const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("could not write " + file.string() + ": is the output directory writable?");
  return out;
}

}  // namespace

void write_report(const std::filesystem::path& out_dir, const std::vector<EpisodeResult>& results,
                  const Summary& summary, const nlohmann::json& extra_summary_fields) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw Error("could not create output directory " + out_dir.string() + ": " + ec.message());
  {
    auto out = open_for_writing(out_dir / "episodes.jsonl");
    for (const auto& r : results) out << result_to_json(r).dump() << '\n';
  }
  write_summary_files(out_dir, summary, extra_summary_fields);
}

void write_summary_files(const std::filesystem::path& out_dir, const Summary& summary,
                         const nlohmann::json& extra_summary_fields) {
  {
    nlohmann::json j = summary_to_json(summary);
    for (const auto& [key, value] : extra_summary_fields.items()) j[key] = value;
    auto out = open_for_writing(out_dir / "summary.json");
    out << j.dump(2) << '\n';
  }
  {
    auto out = open_for_writing(out_dir / "summary.md");
    out << summary_to_markdown(summary);
  }
}

}  // namespace travel
