#pragma once
// Force distribution over the stance feet (paper eq. 3-5), with the moments
// taken about the CoM with correct cross-product matrices (docs/ef1-facts.md B3):
//
//   f* = argmin (A f + F_c)^T S (A f + F_c) + alpha f^T W f,  d_lo <= f <= d_hi
//   A  = [I3 ... I3; [r_1 x] ... [r_k x]],  r_i = foot_i - CoM (body frame)
//   F_c = [m g_body; 0],  g_body = model::GravityInBody(climbing angle, g)
//
// f stacks the forces applied TO THE FEET BY THE SURFACE (body axes, N) of the
// stance legs in leg order, the convention of model::LegStaticsSolver; the
// equilibrium of the robot is A f + F_c = 0 (on a ceiling the surface pulls
// the feet: F_z < 0). Allocation-free after construction.

#include <Eigen/Core>
#include <string>

#include "fgc/box_qp.h"
#include "fgc/model/robot_model.h"
#include "fgc/stance.h"
#include "fgc/util/status.h"
#include "fgc/util/units.h"

namespace fgc {

struct ForceDistributionOptions {
  // 0 floor, pi/2 wall, pi ceiling (rad); sets g_body via model::GravityInBody.
  double climbing_angle_rad = util::kPi;
  // S: wrench-balance weight (6x6 symmetric PSD; rows fx fy fz mx my mz).
  // Default s I6 with s = 500 (docs/ef1-facts.md §4). Use SetScalarS().
  Eigen::Matrix<double, 6, 6> S = 500.0 * Eigen::Matrix<double, 6, 6>::Identity();
  // W: per-foot diagonal force weight (x, y, z), applied to every stance foot
  // (W = I by default).
  Eigen::Vector3d W_diagonal = Eigen::Vector3d::Ones();
  double alpha = 1.0;  // regularisation coefficient (dimensionless), >= 0
  // Box bounds per foot component (N), d_lo <= f <= d_hi. Default +-5 N.
  Eigen::Vector3d lower_N = Eigen::Vector3d::Constant(-5.0);
  Eigen::Vector3d upper_N = Eigen::Vector3d::Constant(5.0);
  // Extra mass on the body at the CoM (kg), added to the robot's mass.
  double payload_kg = 0.0;
  // The stance set is declared unable to carry the load (status kInfeasible)
  // when no force inside the box achieves |A f + F_c|_inf <= this (N, N m).
  // The regularised optimum itself keeps a small residual (~0.02 for s = 500).
  double wrench_tolerance = 1e-6;
  bool check_feasibility = true;
  // Start the QP from the previous solution when the stance set is unchanged.
  bool warm_start = true;
  BoxQpOptions qp;

  void SetScalarS(double s) { S = s * Eigen::Matrix<double, 6, 6>::Identity(); }
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct ForceDistributionSummary {
  util::Status status;     // kInfeasible: the box cannot carry the load
  bool converged = false;  // QP solved (the forces are its optimum)
  BoxQpSummary qp;
  int num_variables = 0;
  Eigen::Matrix<double, 6, 1> wrench_residual = Eigen::Matrix<double, 6, 1>::Zero();  // A f + F_c
  double wrench_residual_norm = 0.0;  // |A f + F_c|_2
  double kkt_residual = 0.0;          // max of the QP's KKT residuals
  // Smallest |A f + F_c|_inf reachable inside the box (only computed when the
  // optimum itself is not within wrench_tolerance and no exact balance inside
  // the box was found by projection; else 0).
  double min_wrench_residual = 0.0;
  // status kInfeasible because no force at all (bounds or not) balances the
  // load, e.g. two diagonal feet whose support line misses the CoM.
  bool balance_impossible = false;
  // Bound state of each force component: [leg][axis], leg order.
  BoundState active[kMaxLegs][3] = {};
  std::string BriefReport() const;
};

class ForceDistributor {
 public:
  ForceDistributor(const model::RobotModel& robot, ForceDistributionOptions options = {});

  // stance: legs in stance; body_p_foot_m: foot positions of all legs (only
  // stance entries are read). forces_N: per leg, zero for swing legs. The
  // previous solution warm-starts the QP when the stance set is unchanged.
  ForceDistributionSummary Solve(const StanceSet& stance, const LegVectors& body_p_foot_m,
                                 LegVectors* forces_N);
  // Forgets the previous solution: the next Solve() starts cold, as a new distributor's first
  // would (same result to the bit), without reallocating the workspace.
  void Reset() { have_last_ = false; }

  const ForceDistributionOptions& options() const { return options_; }
  const model::RobotModel& robot() const { return *robot_; }
  // Gravity force on the CoM in the body frame, m g_body (N).
  const Eigen::Vector3d& weight_N() const { return weight_N_; }

 private:
  const model::RobotModel* robot_;
  ForceDistributionOptions options_;
  Eigen::Vector3d weight_N_;
  BoxQpSolver qp_;
  BoxQpSolver feasibility_qp_;
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxQpVariables> A_;
  QpMatrix H_;
  QpVector g_, lo_, hi_, x_, x_feas_;
  StanceSet last_stance_;
  bool have_last_ = false;
};

}  // namespace fgc
