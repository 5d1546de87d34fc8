#include "common/text/term_index.hpp"

#include <algorithm>
#include <charconv>
#include <sstream>
#include <string_view>

#include "common/core/stable_hash.hpp"

namespace travel {

namespace {

// Bump when the tokenizer, the lemmatizer's use or the way terms are formed changes.
constexpr int kFormat = 1;
constexpr std::string_view kMagic = "travel-term-index";

// The next line of `rest` (without its '\n') into `line`; false at the end.
bool next_line(std::string_view& rest, std::string_view& line) {
  if (rest.empty()) return false;
  const size_t end = rest.find('\n');
  line = rest.substr(0, end);
  rest.remove_prefix(end == std::string_view::npos ? rest.size() : end + 1);
  return true;
}

// The text after `prefix` as a non-negative int.
bool parse_count(std::string_view line, std::string_view prefix, int& out) {
  if (!line.starts_with(prefix)) return false;
  line.remove_prefix(prefix.size());
  const auto [end, error] = std::from_chars(line.data(), line.data() + line.size(), out);
  return error == std::errc{} && end == line.data() + line.size() && out >= 0;
}

// "<id,id,...>;<id,...>;..." as `count` sources of term ids below `terms` (a source may have
// none); false when the text is not exactly that.
bool parse_sources(std::string_view text, int count, int terms, std::vector<std::vector<int>>& sources) {
  if (count == 0) return text.empty();
  sources.reserve(static_cast<size_t>(count));
  const char* at = text.data();
  const char* const end = at + text.size();
  for (int s = 0; s < count; ++s) {
    if (s > 0) {
      if (at == end || *at != ';') return false;
      ++at;
    }
    auto& ids = sources.emplace_back();
    if (at == end || *at == ';') continue;
    const char* const source_end = std::find(at, end, ';');
    ids.reserve(static_cast<size_t>(std::count(at, source_end, ',')) + 1);
    while (true) {
      int t = 0;
      const auto [next, error] = std::from_chars(at, end, t);
      if (error != std::errc{} || t < 0 || t >= terms) return false;
      ids.push_back(t);
      at = next;
      if (at == end || *at != ',') break;
      ++at;
    }
  }
  return at == end;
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
std::string term_index_file_name(const std::string& scan, const std::string& key) {
  return scan + "-" + key + ".terms";
}

std::optional<TermIndex> decode_term_index(std::string_view text, const std::string& key) {
  std::string_view rest = text, line;
  const std::string header = std::string(kMagic) + " " + std::to_string(kFormat) + " " + key;
  if (!next_line(rest, line) || line != header) return std::nullopt;
  int count = 0;
  if (!next_line(rest, line) || !parse_count(line, "terms ", count)) return std::nullopt;
  TermIndex index;
  index.terms.resize(static_cast<size_t>(count));
  for (auto& term : index.terms) {
    if (!next_line(rest, line)) return std::nullopt;
    while (!line.empty()) {
      const size_t space = line.find(' ');
      term.emplace_back(line.substr(0, space));
      line.remove_prefix(space == std::string_view::npos ? line.size() : space + 1);
    }
  }
  if (!next_line(rest, line) || !parse_count(line, "sources ", count)) return std::nullopt;
  const int terms = static_cast<int>(index.terms.size());
  index.sources.reserve(static_cast<size_t>(count));
  for (int v = 0; v < count; ++v) {
    if (!next_line(rest, line)) return std::nullopt;
    const size_t tab = line.find('\t'), second_tab = line.find('\t', tab == std::string_view::npos ? tab : tab + 1);
    int source_count = 0;
    if (second_tab == std::string_view::npos ||
        !parse_count(line.substr(tab + 1, second_tab - tab - 1), "", source_count))
      return std::nullopt;
    auto& [viewpoint, sources] =
        index.sources.emplace_back(std::string(line.substr(0, tab)), std::vector<std::vector<int>>{});
    if (!parse_sources(line.substr(second_tab + 1), source_count, terms, sources)) return std::nullopt;
  }
  if (!next_line(rest, line) || line != "end") return std::nullopt;
  return index;
}

std::string encode_term_index(const TermIndex& index, const std::string& key) {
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
  return out.str();
}

}  // namespace travel
