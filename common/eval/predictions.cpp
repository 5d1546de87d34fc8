#include "common/eval/predictions.hpp"

#include <cmath>
#include <numbers>

#include "common/eval/result_json.hpp"

namespace travel {

namespace {

double heading_between(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double otherwise) {
  const Eigen::Vector3d step = to - from;
  if (step.x() == 0 && step.y() == 0) return otherwise;  // straight up or down: keep facing
  double heading = std::atan2(step.x(), step.y());
  if (heading < 0) heading += 2 * std::numbers::pi;
  return heading;
}

}  // namespace

nlohmann::json prediction_of(const NavGraph& graph, const std::string& instr_id, const Path& path, double start_heading) {
  nlohmann::json trajectory = nlohmann::json::array();
  double heading = start_heading;
  for (size_t i = 0; i < path.size(); ++i) {
    if (i > 0) heading = heading_between(graph.position(graph.require_index(path[i - 1])),
                                         graph.position(graph.require_index(path[i])), heading);
    trajectory.push_back(nlohmann::json::array({path[i], heading, 0.0}));
  }
  return {{"instr_id", instr_id}, {"trajectory", trajectory}};
}

nlohmann::json prediction_of_record(const World& world, const nlohmann::json& record) {
  const std::string id = record.at("id");
  const double heading = record.value("heading", 0.0);
  const Path path = record.at("chosen").is_null() ? Path{record_start(record)} : record.at("chosen").get<Path>();
  // A path of one point needs no graph (a failed episode's scan may not even be readable).
  nlohmann::json entry =
      path.size() == 1
          ? nlohmann::json{{"instr_id", id}, {"trajectory", {nlohmann::json::array({path[0], heading, 0.0})}}}
          : prediction_of(world.scene(record.at("scan").get<std::string>())->full_graph(), id, path, heading);
  if (record.value("task", "") == "reverie") {
    const auto& pointed = record.value("pointed_object", nlohmann::json());
    entry["predObjId"] = pointed.is_null() ? kNoObject : pointed.get<int>();
  }
  return entry;
}

}  // namespace travel
