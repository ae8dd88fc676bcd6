#pragma once
// A robot file from a URDF plus a side file (docs/robot-format.md, "Importing a URDF"): the URDF
// gives the kinematic tree, joint origins and axes, joint limits and the inertials (total mass,
// combined CoM); the side file names each leg's foot link and gives what a URDF cannot hold
// (link lengths for the bending relation, where each link bends, link, joint and ankle
// stiffness, q_nominal, closed-form IK signs, bending model, gravity).

#include <string>

#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"

namespace fgc::model {

// Reads both files and builds the robot. Errors name the file and, for the side file, the key
// path and what was expected ("side.yaml:12: legs[0].foot_link: unknown link 'LF_fot' ...");
// URDF parse errors name the URDF file. The result has passed every check of LoadRobot (it is
// round-tripped through RobotToYaml / ParseRobotYaml), source_path is the URDF's.
util::Expected<RobotModel> ImportUrdf(const std::string& urdf_path, const std::string& side_path);

// The same from texts; `urdf_source` and `side_source` name them in messages.
util::Expected<RobotModel> ImportUrdfText(const std::string& urdf_xml,
                                          const std::string& urdf_source,
                                          const std::string& side_yaml,
                                          const std::string& side_source);

// Roll, pitch, yaw with util::RotationFromRpy(rpy) == R to rounding for every rotation, also at
// pitch +-pi/2, where util::RpyFromRotation loses roll and yaw: yaw first, then roll and pitch
// from Rz(yaw)^T R, whose entries are all well conditioned.
Eigen::Vector3d RpyFromRotationExact(const Eigen::Matrix3d& R);

}  // namespace fgc::model
