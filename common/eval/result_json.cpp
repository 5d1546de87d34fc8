#include "common/eval/result_json.hpp"

#include "common/model_client/call_counters.hpp"

namespace travel {

namespace {

nlohmann::json metrics_json(const metrics::PathMetrics& m) {
  nlohmann::json j = {{"ne", m.ne},     {"sr", m.sr},     {"osr", m.osr}, {"spl", m.spl}, {"tl", m.tl},
                      {"ndtw", m.ndtw}, {"sdtw", m.sdtw}, {"cls", m.cls}, {"dtw", m.dtw}, {"exact_goal", m.exact_goal}};
  if (m.object_goal) {
    j["rgs"] = m.rgs;
    j["rgspl"] = m.rgspl;
  }
  return j;
}

}  // namespace

nlohmann::json usage_to_json(const EpisodeResult& r) {
  nlohmann::json j = model::to_json(r.usage.total());
  j["landmark_fallback"] = r.usage.landmark_fallback();
  j["grounding_cells_naive"] = r.grounding_cells_naive();
  j["grounding_nodes"] = r.grounding_nodes();
  j["grounding_calls"] = r.grounding_calls();
  j["stages"] = nlohmann::json::object();
  for (const auto& [stage, counts] : r.usage.stages) j["stages"][stage] = model::to_json(counts);
  return j;
}

nlohmann::json result_to_json(const EpisodeResult& r) {
  nlohmann::json j;
  j["id"] = r.episode.id;
  j["scan"] = r.episode.scan;
  j["instruction"] = r.episode.instruction;
  j["heading"] = r.episode.heading;
  if (r.episode.task == Task::kReverie) {  // R2R records keep their fields as they were
    j["task"] = "reverie";
    j["target"] = r.target;  // the object the method read from the instruction
    j["target_object"] = r.episode.target_object;
    j["pointed_object"] = r.pointed_object ? nlohmann::json(*r.pointed_object) : nlohmann::json();
  }
  j["start"] = r.episode.reference.empty() ? nlohmann::json() : nlohmann::json(r.episode.reference.front());
  j["landmarks"] = r.landmarks;
  nlohmann::json goals = nlohmann::json::array();
  for (const auto& g : r.goals) goals.push_back({{"id", g.id}, {"score", g.score}});
  j["goals"] = goals;
  j["retrieved_last"] = r.retrieved_last;
  nlohmann::json hypotheses = nlohmann::json::array();
  for (const auto& h : r.hypotheses) hypotheses.push_back(h.path);
  j["hypotheses"] = hypotheses;
  j["grounding"] = r.grounding;
  j["scores"] = r.scores;
  j["chosen_per_repeat"] = r.chosen;
  j["reference"] = r.episode.has_reference ? nlohmann::json(r.episode.reference) : nlohmann::json();
  // A failed episode has no chosen path; its metrics, when its scan could be read, are those of
  // the agent that never moved (failed_as_never_moved).
  j["chosen"] = r.ok() ? nlohmann::json(r.chosen_path(0)) : nlohmann::json();
  j["metrics"] = r.repeat_metrics.empty() ? nlohmann::json() : metrics_json(r.repeat_metrics.front());
  if (r.episode.has_reference && (r.ok() || !r.repeat_metrics.empty())) {
    nlohmann::json repeats = nlohmann::json::array();
    for (const auto& m : r.repeat_metrics) repeats.push_back(metrics_json(m));
    j["metrics_per_repeat"] = repeats;
    j["hypothesis_close"] = r.any_hypothesis_close;
    j["reference_on_map"] = r.reference_on_map;
  }
  j["note"] = r.note.empty() ? nlohmann::json() : nlohmann::json(r.note);
  j["error"] = r.ok() ? nlohmann::json() : nlohmann::json(r.error);
  j["usage"] = usage_to_json(r);
  return j;
}

std::string record_start(const nlohmann::json& record) {
  if (record.contains("start") && record["start"].is_string()) return record["start"].get<std::string>();
  return record.at("reference").at(0).get<std::string>();
}

}  // namespace travel
