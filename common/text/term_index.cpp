#include "common/text/term_index.hpp"


#include <charconv>
#include <fstream>
#include <sstream>
#include <string_view>


#include "common/core/cache_file.hpp"
#include "common/core/stable_hash.hpp"

namespace travel {

namespace {

// Bump when the tokenizer, the lemmatizer's use or the way terms are formed changes.
constexpr int kFormat = 1;
constexpr std::string_view kMagic = "travel-term-index";

std::filesystem::path file_of(const std::filesystem::path& dir, const std::string& scan, const std::string& key) {
  return dir / (scan + "-" + key + ".terms");
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> out;
  if (text.empty()) return out;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(separator, start);
    out.push_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) return out;
    start = end + 1;
  }
}

bool parse_int(std::string_view text, int& out) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc{} && end == text.data() + text.size();
}

}  // namespace

std::string term_index_key(const Scene& scene, bool use_captions, bool use_objects) {
  const std::string format = std::to_string(kFormat);
  std::vector<std::string_view> parts = {format, use_captions ? "captions" : "-", use_objects ? "objects" : "-"};
  for (const auto& id : scene.full_graph().ids()) parts.push_back(id);
  parts.push_back(scene.observations_digest());
  return content_hash(parts);
}

// Lines: the header, "terms N", N lines of space-separated lemmas, "sources V", V lines of
// "<viewpoint>\t<source count>\t<id,id,...>;<id,...>;...", "end".
std::optional<TermIndex> read_term_index(const std::filesystem::path& dir, const std::string& scan,
                                         const std::string& key) {
  std::ifstream in(file_of(dir, scan, key), std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const auto lines = split(text, '\n');
  size_t at = 0;
  auto next = [&](std::string_view& line) {
    if (at >= lines.size()) return false;
    line = lines[at++];
    return true;
  };
  std::string_view line;
  const std::string header = std::string(kMagic) + " " + std::to_string(kFormat) + " " + key;
  if (!next(line) || line != header) return std::nullopt;
  int count = 0;
  if (!next(line) || !line.starts_with("terms ") || !parse_int(line.substr(6), count) || count < 0) return std::nullopt;
  TermIndex index;
  index.terms.resize(static_cast<size_t>(count));
  for (auto& term : index.terms) {
    if (!next(line)) return std::nullopt;
    for (auto word : split(line, ' ')) term.emplace_back(word);
  }
  if (!next(line) || !line.starts_with("sources ") || !parse_int(line.substr(8), count) || count < 0) return std::nullopt;
  index.sources.reserve(static_cast<size_t>(count));
  for (int v = 0; v < count; ++v) {
    if (!next(line)) return std::nullopt;
    const auto fields = split(line, '\t');
    int source_count = 0;
    if (fields.size() != 3 || !parse_int(fields[1], source_count) || source_count < 0) return std::nullopt;
    auto parts = split(fields[2], ';');
    if (source_count == 1 && parts.empty()) parts.emplace_back();  // one source without terms
    if (static_cast<int>(parts.size()) != source_count) return std::nullopt;
    auto& [viewpoint, sources] = index.sources.emplace_back(std::string(fields[0]), std::vector<std::vector<int>>{});
    for (auto source : parts) {
      auto& ids = sources.emplace_back();
      for (auto id : split(source, ',')) {
        int t = 0;
        if (!parse_int(id, t) || t < 0 || t >= static_cast<int>(index.terms.size())) return std::nullopt;
        ids.push_back(t);
      }
    }
  }
  if (!next(line) || line != "end") return std::nullopt;
  return index;
}

void write_term_index(const std::filesystem::path& dir, const std::string& scan, const std::string& key,
                      const TermIndex& index) {
  std::ostringstream out;
  out << kMagic << ' ' << kFormat << ' ' << key << '\n' << "terms " << index.terms.size() << '\n';
  for (const auto& term : index.terms) {
    for (size_t i = 0; i < term.size(); ++i) out << (i ? " " : "") << term[i];
    out << '\n';
  }
  out << "sources " << index.sources.size() << '\n';
  for (const auto& [viewpoint, sources] : index.sources) {
    out << viewpoint << '\t' << sources.size() << '\t';
    for (size_t s = 0; s < sources.size(); ++s) {
      if (s) out << ';';
      for (size_t i = 0; i < sources[s].size(); ++i) out << (i ? "," : "") << sources[s][i];
    }
    out << '\n';
  }
  out << "end\n";
  store_cache_file(file_of(dir, scan, key), out.str(), "term index");
}

}  // namespace travel
