// Fuzz target: robot YAML loader (model::ParseRobotYaml). A robot that loads is
// written back (RobotToYaml) and each of its first legs gets one forward-statics
// solve at its nominal angles (bounded: at most 30 Newton iterations).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fgc/model/leg_statics.h"
#include "fgc/model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto robot = fgc::model::ParseRobotYaml(text, "fuzz.yaml");
  if (!robot.ok()) return 0;
  (void)fgc::model::RobotToYaml(*robot);
  const Eigen::Vector3d force(0.0, 0.0, 0.25 * robot->mass_kg * robot->gravity_mps2);
  for (int i = 0; i < std::min(robot->num_legs(), 4); ++i) {
    fgc::model::LegStaticsSolver solver(*robot, i);
    fgc::model::LegState state;
    (void)solver.SolveForward(robot->legs[i].q_nominal_rad, force, &state);
  }
  return 0;
}
