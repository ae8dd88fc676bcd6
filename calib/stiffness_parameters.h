#pragma once
// The stiffness parameters a load test can identify: link flexural rigidity
// EI per link and bending direction (K_omega = diag(3 EI / L^3)), and joint
// (servo) rotational stiffness K_q. Parameters are either shared by all legs
// (identical legs, e.g. EF-I: one bench-tested leg calibrates all four) or per leg.

#include <string>
#include <vector>

#include "fgc/model/robot_model.h"

namespace fgc::calib {

enum class ParameterScope { kShared, kPerLeg };
const char* ToString(ParameterScope s);
bool FromString(const std::string& s, ParameterScope* out);

struct StiffnessParameter {
  enum class Kind { kLinkEIx, kLinkEIz, kJoint };
  std::string name;  // "link1.EI_x", "q2.stiffness", per leg "LF.link1.EI_x"
  std::string unit;  // "N m^2" or "N m/rad"
  Kind kind = Kind::kLinkEIx;
  int leg = -1;   // -1: shared by all legs
  int index = 0;  // link or joint index within the leg
};

// Parameters of a robot in a scope (links first, then joints; legs in file order).
// Shared scope requires all legs to have the same number of links and joints.
std::vector<StiffnessParameter> MakeStiffnessParameters(const model::RobotModel& robot,
                                                        ParameterScope scope);
// Value of a parameter in a robot (shared: the first leg's value).
double ParameterValue(const model::RobotModel& robot, const StiffnessParameter& p);
// Writes a value (EI -> k = 3 EI / L^3 per leg's own link length).
void SetParameterValue(const StiffnessParameter& p, double value, model::RobotModel* robot);
// True when the parameter applies to leg `leg_index`.
bool AppliesToLeg(const StiffnessParameter& p, int leg_index);

// Position of the parameter that drives entry `entry` of leg `leg`'s local
// stiffness vector [EI_x(l0), EI_z(l0), EI_x(l1), ..., k_q(j0), ...], or -1.
int FindParameter(const std::vector<StiffnessParameter>& params, int leg, int entry, int num_links);

}  // namespace fgc::calib
