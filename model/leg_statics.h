#pragma once
// Compliant statics of one leg (paper eq. 6/7): springs balance J^T F.
//   K_omega * omega      = J_omega(omega, q_t)^T F
//   K_q * (q_t - q_cmd)  = J_q(omega, q_t)^T F
//   foot(omega, q_t)     = target
// F: force applied TO THE FOOT BY THE SURFACE, body axes, N (on the ceiling the
// surface pulls the feet towards itself: F_z < 0).

#include <Eigen/Core>
#include <string>

#include "model/leg_kinematics.h"
#include "model/robot_model.h"
#include "model/util/status.h"

namespace fgc::model {

struct LegStaticsOptions {
  double tolerance_m = 1e-11;  // converged when the position residual (m) is below
  double tolerance_N = 1e-9;   // and the spring-balance residual (N, N m) is below
  int max_iterations = 30;     // Newton iterations
};

struct LegStaticsSummary {
  bool converged = false;
  int iterations = 0;
  double residual_m = 0.0;        // |foot(omega, q_t) - target|
  double balance_residual = 0.0;  // |K x - J^T F| (inf-norm)
  util::Status status;
  std::string BriefReport() const;
};

struct LegState {
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1> q_cmd_rad;     // command q0
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1> q_actual_rad;  // deflected q_t
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDeflections, 1> deflection_m;  // [wx, wz]/link
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();      // force on the foot (body axes)
  Eigen::Vector3d body_p_foot_m = Eigen::Vector3d::Zero();  // deflected foot
};

// Workspace for the statics of one leg (allocation-free after construction).
class LegStaticsSolver {
 public:
  LegStaticsSolver(const RobotModel& robot, int leg_index, LegStaticsOptions options = {});

  // Inverse statics: command angles that put the DEFLECTED foot at the target
  // under `force_N`. `state` on input may hold a warm start (same sizes); on
  // output it holds q_cmd, q_actual, deflection, force and foot.
  LegStaticsSummary SolveInverse(const Eigen::Vector3d& body_p_target_m,
                                 const Eigen::Vector3d& force_N, LegState* state);

  // Forward statics: deflected foot for given command angles and foot force.
  LegStaticsSummary SolveForward(const Eigen::Ref<const Eigen::VectorXd>& q_cmd_rad,
                                 const Eigen::Vector3d& force_N, LegState* state);

  // Displacement statics: foot fixed at body_p_foot_m, commands given; solves
  // the force the surface must apply (used by the whole-robot sag solve).
  LegStaticsSummary SolveFootForce(const Eigen::Ref<const Eigen::VectorXd>& q_cmd_rad,
                                   const Eigen::Vector3d& body_p_foot_m, LegState* state);

  const LegModel& leg() const { return *leg_; }
  const RobotModel& robot() const { return *robot_; }

 private:
  const RobotModel* robot_;
  const LegModel* leg_;
  LegStaticsOptions options_;
  // Implementation-defined scratch space lives here (fixed-size, no heap).
  struct Workspace;
  std::shared_ptr<Workspace> ws_;
};

}  // namespace fgc::model
