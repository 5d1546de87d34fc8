#pragma once
// Writes OUT/episodes.jsonl, OUT/summary.json and OUT/summary.md.
#include <filesystem>
#include <vector>

#include "common/eval/summary.hpp"
#include "common/pipeline/episode_result.hpp"

namespace travel {

void write_report(const std::filesystem::path& out_dir, const std::vector<EpisodeResult>& results,
                  const Summary& summary, const nlohmann::json& extra_summary_fields = nlohmann::json::object());

// OUT/summary.json and OUT/summary.md only, for a writer that streams episodes.jsonl itself.
void write_summary_files(const std::filesystem::path& out_dir, const Summary& summary,
                         const nlohmann::json& extra_summary_fields = nlohmann::json::object());

}  // namespace travel
