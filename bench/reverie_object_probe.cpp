// travel-bench-reverie-object-probe: for bench/reverie_object_probe.py. For each scan of a list
// of (scan, target phrase) pairs, writes every object box of the scan's objects file (object id,
// viewpoint, view, the share of the view it fills, its caption sector and row) and, per target,
// the similarity of the target to the caption that box lies in, exactly as the pointer
// (common/backends/object_pointer.cpp) computes it. Reads no object names.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <unordered_map>
#include <vector>

#include "common/backends/object_pointer.hpp"
#include "common/env/data_root.hpp"
#include "common/env/observations.hpp"
#include <nlohmann/json.hpp>
#include "common/text/lemmatizer.hpp"
#include "common/text/phrase_matcher.hpp"
#include "common/text/tokenizer.hpp"

namespace {

std::vector<std::string> caption_terms(const std::string& caption) {
  auto& lemmatizer = travel::text::Lemmatizer::instance();
  std::vector<std::string> lemmas;
  for (const auto& w : travel::text::words(caption))
    if (!travel::text::is_stop_word(w)) lemmas.push_back(lemmatizer.noun_lemma(w));
  std::vector<std::string> terms;
  for (size_t i = 0; i < lemmas.size(); ++i) {
    terms.push_back(lemmas[i]);
    if (i + 1 < lemmas.size()) terms.push_back(lemmas[i] + " " + lemmas[i + 1]);
  }
  return terms;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data, pairs_file, out;
  CLI::App app{"travel-bench-reverie-object-probe"};
  app.add_option("--data", data)->required();
  app.add_option("--pairs", pairs_file, "lines: scan TAB target")->required();
  app.add_option("--out", out)->required();
  CLI11_PARSE(app, argc, argv);

  std::map<std::string, std::vector<std::string>> targets;
  {
    std::ifstream in(pairs_file);
    std::string line;
    while (std::getline(in, line)) {
      const auto tab = line.find('\t');
      if (tab == std::string::npos) continue;
      auto& list = targets[line.substr(0, tab)];
      const std::string t = line.substr(tab + 1);
      if (std::find(list.begin(), list.end(), t) == list.end()) list.push_back(t);
    }
  }
  travel::EmbeddedTextOptions options;
  options.use_objects = false;
  const travel::PhraseMatcher matcher(options);
  const travel::DataRoot root(data);
  for (const auto& [scan, list] : targets) {
    const auto store = travel::ObservationStore::load(root.captions(scan), root.objects(scan));
    std::ifstream objects_json(root.objects(scan));
    // The viewpoints in a stable order: those of the objects file as the store has them.
    std::vector<std::string> vps;
    {
      const auto doc = nlohmann::json::parse(objects_json);
      for (const auto& [vp, _] : doc.items()) vps.push_back(vp);
      std::sort(vps.begin(), vps.end());
    }
    struct Box {
      int object, vp, view, sector, row;
      double share;
      const std::string* caption;
    };
    std::vector<Box> boxes;
    for (size_t v = 0; v < vps.size(); ++v) {
      const travel::NodeObservation* node = store.find(vps[v]);
      if (!node) continue;
      for (const auto& object : node->objects)
        for (size_t i = 0; i < object.views.size(); ++i) {
          const int view = object.views[i];
          const std::array<int, 4> box = i < object.boxes.size() ? object.boxes[i] : std::array<int, 4>{0, 0, 640, 480};
          const double share = std::max(0.0, box[2] * static_cast<double>(box[3])) / (640.0 * 480.0);
          const int row = std::clamp(view / 12, 0, 2);
          const int sector = travel::ObjectPointer::sector_of(view, box);
          const std::string* caption = nullptr;
          if (node->has_captions) {
            const auto& s = node->captions[static_cast<size_t>(sector)];
            caption = row == 0 ? &s.down : row == 1 ? &s.middle : &s.top;
          }
          boxes.push_back({object.id, static_cast<int>(v), view, sector, row, share, caption});
        }
    }
    {
      std::ofstream f(out + "/" + scan + ".boxes.tsv");
      for (const auto& b : boxes)
        f << b.object << '\t' << vps[static_cast<size_t>(b.vp)] << '\t' << b.view << '\t' << b.sector << '\t' << b.row
          << '\t' << b.share << '\n';
    }
    {
      std::ofstream f(out + "/" + scan + ".targets.txt");
      for (const auto& t : list) f << t << '\n';
    }
    std::unordered_map<const std::string*, std::vector<travel::PhraseVector>> terms;
    for (const auto& b : boxes)
      if (b.caption && !terms.count(b.caption))
        for (const auto& t : caption_terms(*b.caption)) terms[b.caption].push_back(matcher.embed(t));
    std::ofstream f(out + "/" + scan + ".sims.bin", std::ios::binary);
    for (const auto& t : list) {
      const travel::PhraseVector query = matcher.embed(t);
      std::unordered_map<const std::string*, float> sim;
      std::vector<float> row;
      row.reserve(boxes.size());
      for (const auto& b : boxes) {
        if (!b.caption) {
          row.push_back(-1.0f);
          continue;
        }
        auto [it, inserted] = sim.emplace(b.caption, 0.0f);
        if (inserted) {
          double best = 0;
          for (const auto& term : terms[b.caption]) best = std::max(best, matcher.similarity(query, term));
          it->second = static_cast<float>(best);
        }
        row.push_back(it->second);
      }
      f.write(reinterpret_cast<const char*>(row.data()), static_cast<std::streamsize>(row.size() * sizeof(float)));
    }
    std::cerr << scan << ": " << boxes.size() << " boxes, " << list.size() << " targets\n";
  }
  return 0;
}
