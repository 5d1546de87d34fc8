#include "common/backends/pointer_prior.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "common/backends/object_boxes.hpp"
#include "common/core/cache_file.hpp"
#include "common/core/error.hpp"
#include "common/core/file_bytes.hpp"
#include "common/core/stable_hash.hpp"
#include "common/domain/landmark_extractor.hpp"
#include "common/env/r2r_episodes.hpp"
#include "common/method/object_target.hpp"
#include "common/text/landmark_extractor.hpp"
#include "common/text/lemmatizer.hpp"
#include "common/text/tokenizer.hpp"

namespace travel {

namespace {

// Bump when bins_of, word_of or the counting change.
constexpr std::string_view kFormat = "pointer-prior 1";
// Each feature's number of bins, in the order bins_of gives them.
constexpr std::array<int, PointerPrior::kFeatures> kBinCounts{3, 5, 6, 5, 5, 6, 2, 8, 6, 6, 6, 4};

int clamped(double value, int bins) { return std::clamp(static_cast<int>(std::floor(value)), 0, bins - 1); }

// Of a box's share of the view: 10^-4 .. 1 in steps of 10^(2/3).
int size_bin(double share) { return clamped((std::log10(std::max(share, 1e-6)) + 4) * 1.5, 6); }

}  // namespace

PointerPrior::Counts::Counts() {
  for (size_t f = 0; f < kFeatures; ++f) bins[f].assign(static_cast<size_t>(kBinCounts[f]), 0.0);
}

PointerPrior::Bins PointerPrior::bins_of(const ObjectSighting& object, int viewpoints) {
  size_t largest = 0;
  double largest_share = -1, total = 0;
  int rows = 0;
  for (size_t i = 0; i < object.views.size(); ++i) {
    const double share = view_share(box_in_view(object, i));
    total += share;
    rows |= 1 << std::clamp(object.views[i] / 12, 0, 2);
    if (share > largest_share) largest_share = share, largest = i;
  }
  const auto [x, y, w, h] = box_in_view(object, largest);
  const int row = std::clamp(object.views.empty() ? 1 : object.views[largest] / 12, 0, 2);
  const double centre_y = (y + h / 2.0) / kViewHeight;
  const double elevation = (row - 1) * 30.0 + (0.5 - centre_y) * 60.0;  // degrees, up positive
  const bool touches = x <= 1 || x + w >= kViewWidth - 1 || y <= 1 || y + h >= kViewHeight - 1;
  return {row,
          clamped((elevation + 75) / 30, 5),
          size_bin(largest_share),
          clamped(std::log2(std::max(w, 1) / static_cast<double>(std::max(h, 1))) + 2.5, 5),
          std::min(4, static_cast<int>(object.views.size())),
          clamped(std::log2(viewpoints + 1.0), 6),
          touches ? 1 : 0,
          rows,
          size_bin(total),
          clamped(h / kViewHeight * 6, 6),
          clamped(w / kViewWidth * 6, 6),
          clamped(centre_y * 4, 4)};
}

std::string PointerPrior::word_of(std::string_view target) {
  const auto words = text::words(target);
  return words.empty() ? std::string() : text::Lemmatizer::instance().noun_lemma(words.back());
}

void PointerPrior::count(const std::string& word, const Bins& bins, bool is_target) {
  for (Counts* counts : {is_target ? &words_[word].target : &words_[word].other, is_target ? &all_.target : &all_.other}) {
    counts->total += 1;
    for (size_t f = 0; f < kFeatures; ++f) counts->bins[f][static_cast<size_t>(std::clamp(bins[f], 0, kBinCounts[f] - 1))] += 1;
  }
}

double PointerPrior::probability(const Counts& counts, const Counts& all, size_t feature, int bin) {
  const auto b = static_cast<size_t>(std::clamp(bin, 0, kBinCounts[feature] - 1));
  const double overall = (all.bins[feature][b] + 1) / (all.total + kBinCounts[feature]);
  return (counts.bins[feature][b] + kShrink * overall) / (counts.total + kShrink);
}

double PointerPrior::log_ratio(const std::string& word, const Bins& bins) const {
  const auto it = words_.find(word);
  if (it == words_.end() || it->second.target.total == 0) return 0;
  double sum = 0;
  for (size_t f = 0; f < kFeatures; ++f)
    sum += std::log(probability(it->second.target, all_.target, f, bins[f]) /
                    probability(it->second.other, all_.other, f, bins[f]));
  return sum;
}

PointerPrior PointerPrior::fit(const std::vector<Episode>& episodes, const LandmarkExtractor& extractor,
                               const std::map<std::string, ObservationStore>& objects_by_scan) {
  std::map<std::string, std::map<int, int>> seeing;  // scan -> object -> viewpoints that see it
  for (const auto& [scan, store] : objects_by_scan)
    for (const auto& [vp, node] : store.nodes())
      for (const auto& object : node.objects)
        if (!object.views.empty()) ++seeing[scan][object.id];
  PointerPrior prior;
  for (const auto& episode : episodes) {
    const auto store = objects_by_scan.find(episode.scan);
    if (store == objects_by_scan.end() || episode.reference.empty()) continue;
    const NodeObservation* goal = store->second.find(episode.reference.back());
    if (!goal) continue;
    std::vector<const ObjectSighting*> seen;
    for (const auto& object : goal->objects)
      if (!object.views.empty()) seen.push_back(&object);
    const bool target_seen = std::any_of(seen.begin(), seen.end(), [&](const ObjectSighting* o) { return o->id == episode.target_object; });
    if (!target_seen || seen.size() < 2) continue;
    const std::string word = word_of(target_object(episode.instruction, extractor.extract(episode.instruction)));
    if (word.empty()) continue;
    for (const ObjectSighting* object : seen)
      prior.count(word, bins_of(*object, seeing[episode.scan][object->id]), object->id == episode.target_object);
  }
  return prior;
}

// One line per word and side: "word TAB t|o TAB total TAB bins of feature 0 (space separated) TAB ...",
// every word's first as "*".
std::string PointerPrior::serialize() const {
  std::ostringstream out;
  out.precision(17);
  const auto line = [&out](const std::string& word, char side, const Counts& counts) {
    out << word << '\t' << side << '\t' << counts.total;
    for (const auto& bins : counts.bins) {
      out << '\t';
      for (size_t b = 0; b < bins.size(); ++b) out << (b ? " " : "") << bins[b];
    }
    out << '\n';
  };
  line("*", 't', all_.target);
  line("*", 'o', all_.other);
  for (const auto& [word, counts] : words_) line(word, 't', counts.target), line(word, 'o', counts.other);
  return out.str();
}

std::optional<PointerPrior> PointerPrior::parse(std::string_view text) {
  PointerPrior prior;
  std::istringstream in{std::string(text)};
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string word, side;
    Counts counts;
    if (!std::getline(fields, word, '\t') || !std::getline(fields, side, '\t') || !(fields >> counts.total)) return std::nullopt;
    for (auto& bins : counts.bins)
      for (double& value : bins)
        if (!(fields >> value)) return std::nullopt;
    if (side != "t" && side != "o") return std::nullopt;
    WordCounts& into = word == "*" ? prior.all_ : prior.words_[word];
    (side == "t" ? into.target : into.other) = counts;
    header = header || word == "*";
  }
  if (!header) return std::nullopt;
  return prior;
}

PointerPrior counted_pointer_prior(const DataRoot& root, const std::filesystem::path& cache_dir) {
  const auto training_file = root.split("train", Task::kReverie);
  const std::string episodes_text = read_file_bytes(training_file);
  const auto episodes = parse_r2r_episodes(episodes_text, training_file.string(), {}, Task::kReverie);
  std::set<std::string> scans;
  for (const auto& e : episodes) scans.insert(e.scan);
  FastContentHasher key;
  key.add(kFormat);
  key.add(episodes_text);
  std::map<std::string, std::string> objects_text;
  for (const auto& scan : scans) {
    const auto file = root.objects(scan);
    if (!std::filesystem::exists(file)) continue;  // a scan without objects has nothing to count
    key.add(scan);
    key.add(objects_text[scan] = read_file_bytes(file));
  }
  return read_or_build_cache(
      cache_dir, key.hex() + ".prior", "pointer prior",
      [&] {
        std::map<std::string, ObservationStore> objects;
        for (const auto& [scan, text] : objects_text)
          objects[scan] = ObservationStore::parse(std::nullopt, "", text, root.objects(scan).string());
        const EmbeddedLandmarkExtractor extractor;
        return PointerPrior::fit(episodes, extractor, objects);
      },
      PointerPrior::parse, [](const PointerPrior& prior) { return prior.serialize(); });
}

}  // namespace travel
