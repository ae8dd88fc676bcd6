#pragma once
// Whole-robot sag (paper Fig. 1a): the stance feet are fixed on the surface,
// the legs are held at their command angles; gravity on the CoM makes the body
// settle at the static equilibrium of all leg springs. Solves the body pose.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fgc/model/leg_statics.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"
#include "fgc/util/units.h"

namespace fgc::model {

struct SagOptions {
  double climbing_angle_rad = util::kPi;  // 0 floor, pi/2 wall, pi ceiling
  double tolerance = 1e-10;               // on the force (N) and moment (N m) balance
  int max_iterations = 50;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct SagProblem {
  std::vector<Eigen::VectorXd> q_cmd_rad;  // per leg (all legs)
  std::vector<bool> stance;                // per leg
  // Foot anchor points on the surface, expressed in the NOMINAL body frame
  // (body parallel to the surface at its reference pose). Empty = rigid FK of
  // q_cmd at the nominal pose ("robot placed rigidly, then loaded").
  std::vector<Eigen::Vector3d> nominal_body_p_anchor_m;
  // Extra payload on the body (kg, at the CoM), e.g. for whole-robot load tests.
  double payload_kg = 0.0;
};

struct SagResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;
  util::Status status;
  // Body pose relative to the nominal pose: nominal_T_body.
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();       // roll (x), pitch (y), yaw (z), ZYX
  Eigen::Vector3d com_offset_m = Eigen::Vector3d::Zero();  // CoM displacement, nominal frame
  Eigen::Matrix3d nominal_R_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d nominal_p_body_m = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> foot_forces_N;  // per leg (zero for swing), body axes
  std::vector<LegState> legs;                  // per leg
  std::string BriefReport() const;
};

// Newton on the body pose with the exact Jacobian (each stance leg's dF/dp); see
// robot_sag.cpp and docs/model.md. Returns the equilibrium, or an error: invalid
// problem (kInvalidArgument), a stance leg that cannot hold its anchor (its
// status), or kNoConvergence (e.g. fewer than 3 stance legs hanging freely).
util::Expected<SagResult> SolveSag(const RobotModel& robot, const SagProblem& problem,
                                   const SagOptions& options = {});

}  // namespace fgc::model
