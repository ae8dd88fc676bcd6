#pragma once
// The CSV inputs of a whole-robot sag problem (model/robot_sag.h): the command angles of every
// leg and, optionally, the stance foot anchors. Errors name file:line and what was expected.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"

namespace fgc::model {

// Command angles, header "leg,q1_rad,...,qm_rad" (a column per joint in chain order, rad), one
// row per leg of `robot`, in any order. Returns q_cmd_rad per leg (robot order). Errors: unknown
// or repeated leg, a missing qj_rad column, a cell that is not a finite angle, a leg without a row.
util::Expected<std::vector<Eigen::VectorXd>> ReadQCmdCsv(const RobotModel& robot,
                                                         const std::string& path);

// Stance foot anchors, header "leg,x_m,y_m,z_m" (nominal body frame, m); every stance leg needs a
// row, swing legs may have one. Legs without a row get the rigid FK of `q_cmd_rad` (unused by the
// sag solve, which anchors stance feet only).
util::Expected<std::vector<Eigen::Vector3d>> ReadAnchorsCsv(
    const RobotModel& robot, const std::string& path, const std::vector<bool>& stance,
    const std::vector<Eigen::VectorXd>& q_cmd_rad);

}  // namespace fgc::model
