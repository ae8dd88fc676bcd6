#include "fgc/calib/stiffness_parameters.h"

#include "fgc/util/status.h"

namespace fgc::calib {

const char* ToString(ParameterScope s) {
  return s == ParameterScope::kShared ? "shared" : "per-leg";
}

bool FromString(const std::string& s, ParameterScope* out) {
  if (s == "shared")
    *out = ParameterScope::kShared;
  else if (s == "per-leg")
    *out = ParameterScope::kPerLeg;
  else
    return false;
  return true;
}

std::vector<StiffnessParameter> MakeStiffnessParameters(const model::RobotModel& robot,
                                                        ParameterScope scope) {
  FGC_CHECK(robot.num_legs() > 0, "robot without legs");
  std::vector<StiffnessParameter> out;
  const int first = 0;
  const int last = scope == ParameterScope::kShared ? 0 : robot.num_legs() - 1;
  if (scope == ParameterScope::kShared) {
    for (const model::LegModel& leg : robot.legs)
      FGC_CHECK(leg.num_links() == robot.legs[0].num_links() &&
                    leg.num_joints() == robot.legs[0].num_joints(),
                "shared stiffness scope needs legs of equal structure; use per-leg");
  }
  for (int l = first; l <= last; ++l) {
    const model::LegModel& leg = robot.legs[l];
    const std::string prefix = scope == ParameterScope::kShared ? "" : leg.name + ".";
    const int leg_id = scope == ParameterScope::kShared ? -1 : l;
    for (int i = 0; i < leg.num_links(); ++i) {
      out.push_back({prefix + leg.links[i].name + ".EI_x", "N m^2",
                     StiffnessParameter::Kind::kLinkEIx, leg_id, i});
      out.push_back({prefix + leg.links[i].name + ".EI_z", "N m^2",
                     StiffnessParameter::Kind::kLinkEIz, leg_id, i});
    }
  }
  for (int l = first; l <= last; ++l) {
    const model::LegModel& leg = robot.legs[l];
    const std::string prefix = scope == ParameterScope::kShared ? "" : leg.name + ".";
    const int leg_id = scope == ParameterScope::kShared ? -1 : l;
    for (int j = 0; j < leg.num_joints(); ++j)
      out.push_back({prefix + leg.joints[j].name + ".stiffness", "N m/rad",
                     StiffnessParameter::Kind::kJoint, leg_id, j});
  }
  return out;
}

double ParameterValue(const model::RobotModel& robot, const StiffnessParameter& p) {
  const model::LegModel& leg = robot.legs[p.leg < 0 ? 0 : p.leg];
  switch (p.kind) {
    case StiffnessParameter::Kind::kLinkEIx:
      return leg.links[p.index].EI_x_Nm2();
    case StiffnessParameter::Kind::kLinkEIz:
      return leg.links[p.index].EI_z_Nm2();
    case StiffnessParameter::Kind::kJoint:
      return leg.joints[p.index].stiffness_Nm_per_rad;
  }
  return 0.0;
}

bool AppliesToLeg(const StiffnessParameter& p, int leg_index) {
  return p.leg < 0 || p.leg == leg_index;
}

void SetParameterValue(const StiffnessParameter& p, double value, model::RobotModel* robot) {
  for (int l = 0; l < robot->num_legs(); ++l) {
    if (!AppliesToLeg(p, l)) continue;
    model::LegModel& leg = robot->legs[l];
    if (p.kind == StiffnessParameter::Kind::kJoint) {
      leg.joints[p.index].stiffness_Nm_per_rad = value;
      continue;
    }
    model::Link& link = leg.links[p.index];
    const double k = 3.0 * value / (link.length_m * link.length_m * link.length_m);
    (p.kind == StiffnessParameter::Kind::kLinkEIx ? link.k_x_N_per_m : link.k_z_N_per_m) = k;
  }
}

int FindParameter(const std::vector<StiffnessParameter>& params, int leg, int entry,
                  int num_links) {
  for (std::size_t i = 0; i < params.size(); ++i) {
    const StiffnessParameter& p = params[i];
    if (!AppliesToLeg(p, leg)) continue;
    if (entry < 2 * num_links) {
      const auto kind =
          entry % 2 == 0 ? StiffnessParameter::Kind::kLinkEIx : StiffnessParameter::Kind::kLinkEIz;
      if (p.kind == kind && p.index == entry / 2) return static_cast<int>(i);
    } else if (p.kind == StiffnessParameter::Kind::kJoint && p.index == entry - 2 * num_links) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace fgc::calib
