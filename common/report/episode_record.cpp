#include "common/report/episode_record.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "common/core/error.hpp"

namespace travel::report {

std::string EpisodeRecord::outcome() const {
  if (!ok()) return "error";
  return sr && *sr > 0.5 ? "success" : "failure";
}

const std::vector<std::vector<double>>* EpisodeRecord::chosen_grounding() const {
  if (chosen < 0 || chosen >= static_cast<int>(grounding.size())) return nullptr;
  return &grounding[chosen];
}

namespace {

std::optional<double> optional_number(const nlohmann::json& metrics, const char* key) {
  if (!metrics.is_object() || !metrics.contains(key)) return std::nullopt;
  const auto& value = metrics[key];
  if (value.is_boolean()) return value.get<bool>() ? 1.0 : 0.0;  // sr and osr are written as booleans
  if (!value.is_number()) return std::nullopt;
  return value.get<double>();
}

}  // namespace

EpisodeRecord parse_episode_record(const nlohmann::json& j) {
  EpisodeRecord r;
  r.id = j.at("id").get<std::string>();
  r.scan = j.at("scan").get<std::string>();
  r.instruction = j.value("instruction", "");
  r.landmarks = j.value("landmarks", std::vector<std::string>{});
  if (j.value("task", "") == "reverie") {
    r.object_goal = true;
    r.target = j.value("target", "");
    r.target_object = j.value("target_object", -1);
    if (j.contains("pointed_object") && j["pointed_object"].is_number_integer()) r.pointed_object = j["pointed_object"];
  }
  for (const auto& g : j.value("goals", nlohmann::json::array()))
    r.goals.emplace_back(g.at("id").get<std::string>(), g.at("score").get<double>());
  r.hypotheses = j.value("hypotheses", std::vector<Path>{});
  r.grounding = j.value("grounding", decltype(r.grounding){});
  r.scores = j.value("scores", std::vector<double>{});
  const auto chosen = j.value("chosen_per_repeat", std::vector<int>{});
  if (!chosen.empty()) r.chosen = chosen.front();
  if (j.contains("chosen") && j["chosen"].is_array()) r.chosen_path = j["chosen"].get<Path>();
  if (j.contains("reference") && j["reference"].is_array()) r.reference = j["reference"].get<Path>();
  const nlohmann::json metrics = j.value("metrics", nlohmann::json());
  r.ndtw = optional_number(metrics, "ndtw");
  r.sr = optional_number(metrics, "sr");
  r.spl = optional_number(metrics, "spl");
  r.ne = optional_number(metrics, "ne");
  if (j.contains("error") && j["error"].is_string()) r.error = j["error"].get<std::string>();
  if (j.contains("note") && j["note"].is_string()) r.note = j["note"].get<std::string>();
  return r;
}


std::vector<EpisodeRecord> read_episode_records(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error("could not read " + file.string() + ": is it a run's output directory (travel run --out)?");
  std::vector<EpisodeRecord> records;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    try {
      records.push_back(parse_episode_record(nlohmann::json::parse(line)));
    } catch (const nlohmann::json::exception& e) {
      throw Error(file.string() + ":" + std::to_string(number) + ": not an episode record: " + e.what());
    }
  }
  return records;
}

}  // namespace travel::report
