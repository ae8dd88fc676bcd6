#pragma once
// Compliant statics of one leg (paper eq. 6/7): springs balance J^T F.
//   K_omega * omega      = J_omega(omega, q_t)^T F
//   K_q * (q_t - q_cmd)  = J_q(omega, q_t)^T F
//   foot(omega, q_t)     = target
// q_t is the actual (deflected) joint angle, q_actual below; see docs/model.md
// for the naming (q_actual, q_rigid, q_cmd, dq = q_cmd - q_rigid).
// F: force applied TO THE FOOT BY THE SURFACE, body axes, N (on the ceiling the
// surface pulls the feet towards itself: F_z < 0).

#include <Eigen/Core>
#include <string>

#include "fgc/model/leg_kinematics.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"

namespace fgc::model {

struct LegStaticsOptions {
  double tolerance_m = 1e-11;  // converged when the position residual (m) is below
  double tolerance_N = 1e-9;   // and the spring-balance residual (N, N m) is below
  int max_iterations = 30;     // Newton iterations
  // Model validity (a converged equilibrium outside it is reported as not
  // converged, kInfeasible, naming the leg, joint or link and the value):
  // joint angles (command and actual) within the robot file's limits
  // (joints[].lower_rad/upper_rad, default +-pi), and every link's tip
  // deflection |(wx, wz)| at most this fraction of its length (the cantilever
  // model is a small-deflection model; EF-I's deflections are < 0.1). inf = off.
  double max_deflection_ratio = 0.5;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct LegStaticsSummary {
  bool converged = false;
  int iterations = 0;
  double residual_m = 0.0;        // |foot(omega, q_t) - target|
  double balance_residual = 0.0;  // |K x - J^T F| (inf-norm)
  bool valid = true;  // false: the equilibrium lies outside the model's validity (see options)
  util::Status status;
  std::string BriefReport() const;
};

struct LegState {
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1> q_cmd_rad;          // command q0
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1> q_actual_rad;       // deflected q_t
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDeflections, 1> deflection_m;  // [wx, wz]/link
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();        // force on the foot (body axes)
  Eigen::Vector3d body_p_foot_m = Eigen::Vector3d::Zero();  // deflected foot
};

namespace detail {
// Unknowns of the largest statics problem: [omega; q_actual; F].
inline constexpr int kMaxStaticsUnknowns = kMaxLegVariables + 3;
using StaticsVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStaticsUnknowns, 1>;
using StaticsMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStaticsUnknowns,
                                    kMaxStaticsUnknowns>;
// Scratch space of LegStaticsSolver: fixed-capacity Eigen types (no heap), copied
// with the solver, so copies never share state.
struct LegStaticsWorkspace {
  LegDerivatives deriv;
  ChainMotions motions;                                    // first pass of deriv (for H)
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();       // force of the last evaluation
  StaticsMatrix A;                                         // Newton matrix d r / d y
  StaticsVector r, y, dy, y_trial;                         // residual, unknowns, step, trial point
  StaticsMatrix lu;                                        // scratch right-hand sides / solutions
  Eigen::Matrix3d dforce_dfoot = Eigen::Matrix3d::Zero();  // last SolveFootForce, N/m
};
}  // namespace detail

// Statics of one leg. Holds a pointer to `robot` (which must outlive it) and its
// own workspace: allocation-free after construction, copyable (about 23 KB, no
// heap), and copies are independent. Not thread-safe per instance (use one solver per thread).
//
// Unknowns are solved by Newton's method with the exact Jacobian (analytic second
// derivatives of the foot position, see ComputeLegDerivatives) and a backtracking
// line search. Infinite stiffness (.inf) makes the matching deflection exactly 0.
// Warm start: if `state` holds vectors of the right sizes with finite values they
// are the initial guess (deflection, q_actual, and for SolveFootForce the force);
// otherwise a cold start (rigid IK / command angles, zero deflection) is used, and
// a failed warm start is retried cold. On failure `state` stays finite.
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
  const LegStaticsOptions& options() const { return options_; }
  int leg_index() const { return leg_index_; }

  // d force / d foot (N/m, body axes) at the last converged SolveFootForce: the
  // leg's Cartesian stiffness seen by the surface (used by the sag Jacobian).
  const Eigen::Matrix3d& foot_force_jacobian() const { return ws_.dforce_dfoot; }

 private:
  enum class Mode { kInverse, kForward, kFootForce };
  LegStaticsSummary Solve(Mode mode, const Eigen::Vector3d& body_p_foot_m,
                          const Eigen::Vector3d& force_N, const double* q_cmd, LegState* state);
  bool Newton(Mode mode, const Eigen::Vector3d& body_p_foot_m, const Eigen::Vector3d& force_N,
              const double* q_cmd, LegStaticsSummary* sum);
  // Residual ws_.r at y (returns the merit); Linearize() then fills ws_.A = d r / d y there
  // (hessian_ready: ws_.deriv.H already holds the force Hessian at y).
  double Evaluate(Mode mode, const detail::StaticsVector& y, const Eigen::Vector3d& body_p_foot_m,
                  const Eigen::Vector3d& force_N, const double* q_cmd);
  void Linearize(Mode mode, bool hessian_ready = false);

  const RobotModel* robot_;
  const LegModel* leg_;
  int leg_index_ = 0;
  LegStaticsOptions options_;
  // Compliance 1 / k per variable [omega; q] (0 for infinite stiffness).
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxLegVariables, 1> compliance_;
  double length_scale_m_ = 0.1;  // sum of link lengths: scales joint residuals (rad -> m)
  detail::LegStaticsWorkspace ws_;
};

}  // namespace fgc::model
