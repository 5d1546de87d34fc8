#include "common/env/data_check.hpp"

#include <optional>
#include <set>
#include <tuple>

#include "common/env/r2r_episodes.hpp"
#include "common/env/nav_graph.hpp"
#include "common/env/observation_coverage.hpp"
#include "common/env/observations.hpp"

namespace travel {

namespace {

using State = DataPart::State;

const char* const kR2rSource =
    "Room-to-Room: R2R_<split>.json from the Matterport3DSimulator repository "
    "(github.com/peteanderson80/Matterport3DSimulator, tasks/R2R/data/download.sh) into DATA/r2r/";
const char* const kReverieSource =
    "REVERIE: REVERIE_<split>.json from github.com/YuankaiQi/REVERIE (tasks/REVERIE/data/ for val seen, "
    "tasks/REVERIE/data_v2/ for train) into DATA/reverie/";
const char* const kConnectivitySource =
    "Matterport3DSimulator's connectivity/ folder (github.com/peteanderson80/Matterport3DSimulator) "
    "into DATA/mp3d/connectivity/";
const char* const kCaptionsSource =
    "NavGPT's BLIP-2 observations (github.com/GengzeZhou/NavGPT, its preprocessed R2R data), "
    "as {viewpoint: captions} per scan into DATA/observations/captions/<scan>.json";
const char* const kObjectsSource =
    "REVERIE's BBox folder (github.com/YuankaiQi/REVERIE, tasks/REVERIE/data/BBox): "
    "travel data import-reverie --bbox-dir BBox --out DATA/observations/objects";

std::string list_some(const std::vector<std::string>& names, size_t shown = 5) {
  std::string text;
  for (size_t i = 0; i < names.size() && i < shown; ++i) text += (i ? ", " : "") + names[i];
  if (names.size() > shown) text += ", ... (" + std::to_string(names.size()) + " in all)";
  return text;
}

std::string count_of(size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string relative(const DataRoot& root, const std::filesystem::path& file) {
  return std::filesystem::relative(file, root.root()).string();
}

DataPart episodes_part(const DataRoot& root, const std::string& name, const std::string& split, Task task,
                       std::set<std::string>* scans) {
  DataPart part;
  part.name = name;
  const auto file = root.split(split, task);
  if (!std::filesystem::exists(file)) {
    part.state = State::kMissing;
    part.detail = relative(root, file);
    part.source = task == Task::kReverie ? kReverieSource : kR2rSource;
    return part;
  }
  try {
    const auto episodes = load_r2r_episodes(file, {}, task);
    std::set<std::string> found, paths;
    // A REVERIE entry is a (path, target object) pair: "515 paths" of val seen, as its README counts.
    for (const auto& e : episodes)
      found.insert(e.scan), paths.insert(e.task == Task::kReverie ? e.id.substr(0, e.id.rfind('_')) : e.id.substr(0, e.id.find('_')));
    part.detail = relative(root, file) + ": " + count_of(paths.size(), "path") + ", " + count_of(episodes.size(), "episode") + ", " +
                  count_of(found.size(), "scan");
    if (scans) *scans = std::move(found);
  } catch (const std::exception& e) {
    part.state = State::kMalformed;
    part.detail = e.what();
  }
  return part;
}

// One kind of per-scan file: found for every scan, else the scans whose file is missing or the
// first that does not parse.
struct PerScan {
  std::vector<std::string> missing, malformed;
  std::string first_error;
  int viewpoints = 0, covered = 0;
  std::vector<std::string> scans_with_gaps;

  void failed(const std::string& scan, const std::exception& e) {
    malformed.push_back(scan);
    if (first_error.empty()) first_error = e.what();
  }
  DataPart part(const std::string& name, const char* source, const std::string& found_detail) const {
    DataPart p;
    p.name = name;
    if (!malformed.empty()) {
      p.state = State::kMalformed;
      p.detail = "in " + count_of(malformed.size(), "scan") + " (" + list_some(malformed) + "); first: " + first_error;
    } else if (!missing.empty()) {
      p.state = State::kMissing;
      p.detail = "for " + count_of(missing.size(), "scan") + ": " + list_some(missing);
      p.source = source;
    } else if (!scans_with_gaps.empty()) {
      p.state = State::kMissing;
      p.detail = "at " + std::to_string(viewpoints - covered) + " of " + count_of(viewpoints, "viewpoint") + ", in " +
                 count_of(scans_with_gaps.size(), "scan") + ": " + list_some(scans_with_gaps);
      p.source = source;
    } else {
      p.detail = found_detail;
    }
    return p;
  }
};

void count_coverage(const ObservationCoverage& coverage, const std::string& scan, PerScan& captions, PerScan& objects) {
  for (auto [kind, has_file, covered, lacking] :
       {std::tuple{&captions, coverage.captions_file, coverage.with_captions(), coverage.without_captions.size()},
        std::tuple{&objects, coverage.objects_file, coverage.with_objects(), coverage.without_objects.size()}}) {
    if (!has_file) continue;
    kind->viewpoints += coverage.viewpoints;
    kind->covered += covered;
    if (lacking > 0) kind->scans_with_gaps.push_back(scan);
  }
}

}  // namespace

const char* to_string(DataPart::State state) {
  return state == State::kFound ? "found" : state == State::kMissing ? "missing" : "malformed";
}

std::vector<DataPart> check_data_root(const DataRoot& root, const std::string& split, Task task) {
  std::vector<DataPart> parts;
  std::set<std::string> scans;
  parts.push_back(episodes_part(root, "episodes", split, task, &scans));
  if (split != "train" || task != Task::kR2R)
    parts.push_back(episodes_part(root, "train paths", "train", Task::kR2R, nullptr));
  if (parts.front().state != State::kFound) return parts;

  PerScan connectivity, captions, objects;
  int viewpoints = 0;
  for (const auto& scan : scans) {
    const auto graph_file = root.connectivity(scan);
    if (!std::filesystem::exists(graph_file)) {
      connectivity.missing.push_back(scan);
    } else {
      std::optional<NavGraph> graph;
      try {
        graph.emplace(NavGraph::from_connectivity(graph_file, scan));
        viewpoints += graph->size();
      } catch (const std::exception& e) {
        connectivity.failed(scan, e);
      }
      try {  // an unreadable file is reported by the parse below
        if (graph) count_coverage(observation_coverage(root, *graph), scan, captions, objects);
      } catch (const std::exception&) {
      }
    }
    const auto captions_file = root.captions(scan), objects_file = root.objects(scan);
    if (!std::filesystem::exists(captions_file)) captions.missing.push_back(scan);
    if (!std::filesystem::exists(objects_file)) objects.missing.push_back(scan);
    try {  // parsed as a run parses them: every caption's sectors, every object's fields
      ObservationStore::load(captions_file, {});
    } catch (const std::exception& e) {
      captions.failed(scan, e);
    }
    try {
      ObservationStore::load({}, objects_file);
    } catch (const std::exception& e) {
      objects.failed(scan, e);
    }
  }
  const std::string count = count_of(scans.size(), "scan");
  parts.push_back(connectivity.part("connectivity", kConnectivitySource, count + ", " + count_of(viewpoints, "viewpoint")));
  parts.push_back(captions.part("captions", kCaptionsSource,
                                count + ", " + std::to_string(captions.covered) + " viewpoints with captions"));
  parts.push_back(objects.part("objects", kObjectsSource,
                               count + ", " + std::to_string(objects.covered) + " viewpoints with objects"));
  return parts;
}

}  // namespace travel
