// One tick of the online compensator on the installed EF-I robot: prints the largest joint
// offset (rad) and the statics residual (m); exit 1 on any failure.
#include <cstdio>
#include <vector>

#include "fgc/compensator.h"
#include "fgc/gait.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/version.h"

int main() {
  auto robot = fgc::model::LoadRobot(FGC_ROBOT);
  if (!robot.ok()) {
    std::fprintf(stderr, "%s\n", robot.status().message().c_str());
    return 1;
  }
  std::vector<std::string> names;
  for (const auto& leg : robot->legs) names.push_back(leg.name);
  auto gait = fgc::Gait::Create(fgc::GaitOptions{}, names, fgc::NominalFeet(*robot));
  if (!gait.ok()) return 1;
  fgc::OnlineCompensator compensator(*robot);
  fgc::LegVectors feet = fgc::ZeroLegVectors();
  gait->Feet(1.0, &feet);
  const fgc::CompensatorSummary s = compensator.Update(gait->Stance(1.0), feet);
  if (!s.status.ok()) {
    std::fprintf(stderr, "%s\n", s.status.message().c_str());
    return 1;
  }
  double max_dq_rad = 0.0;
  for (int leg = 0; leg < static_cast<int>(robot->legs.size()); ++leg)
    if (compensator.command(leg).dq_rad.size() > 0)
      max_dq_rad = std::max(max_dq_rad, compensator.command(leg).dq_rad.cwiseAbs().maxCoeff());
  std::printf("fgc %s: max |dq| %.6g rad, residual %.3g m\n", fgc::util::ToolVersion().c_str(),
              max_dq_rad, s.max_statics_residual_m);
  return max_dq_rad > 0.0 ? 0 : 1;
}
