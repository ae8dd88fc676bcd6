#include "fgc/distribution_json.h"

#include <string>
#include <vector>

namespace fgc {

nlohmann::json ToJson(const ForceDistributionSummary& summary, const model::RobotModel& robot,
                      const StanceSet& stance, const LegVectors& forces_N,
                      const ForceDistributionOptions& options) {
  static const char* const kAxes[3] = {"x", "y", "z"};
  nlohmann::json forces = nlohmann::json::object();
  nlohmann::json active = nlohmann::json::array();
  for (int i = 0; i < robot.num_legs(); ++i) {
    if (!stance.Has(i)) continue;
    const Eigen::Vector3d& f = forces_N[i];
    forces[robot.legs[i].name] = {f.x(), f.y(), f.z()};
    for (int a = 0; a < 3; ++a) {
      if (summary.active[i][a] == BoundState::kFree) continue;
      const bool lower = summary.active[i][a] == BoundState::kLower;
      active.push_back({{"leg", robot.legs[i].name},
                        {"axis", kAxes[a]},
                        {"bound", lower ? "lower" : "upper"},
                        {"value_N", lower ? options.lower_N(a) : options.upper_N(a)}});
    }
  }
  const Eigen::Matrix<double, 6, 1>& w = summary.wrench_residual;
  nlohmann::json j = {
      {"forces_N", forces},
      {"wrench_residual", summary.wrench_residual_norm},
      {"wrench_residual_vector", std::vector<double>(w.data(), w.data() + 6)},
      {"kkt_residual", summary.kkt_residual},
      {"active_bounds", active},
      {"qp_iterations", summary.qp.iterations},
      {"status", summary.status.ok() ? "ok" : util::ToString(summary.status.code())}};
  if (!summary.status.ok()) j["message"] = summary.status.message();
  return j;
}

}  // namespace fgc
