#include "fgc/calib/bench_prediction.h"

#include <ceres/dynamic_autodiff_cost_function.h>

namespace fgc::calib {
namespace detail {
namespace {

model::RobotModel OneLegRobot(const model::RobotModel& robot, int leg_index) {
  model::RobotModel r;
  r.name = robot.name;
  r.source_path = robot.source_path;
  r.mass_kg = robot.mass_kg;
  r.gravity_mps2 = robot.gravity_mps2;
  r.body_p_com_m = robot.body_p_com_m;
  r.bending = robot.bending;
  r.legs.push_back(robot.legs.at(leg_index));
  return r;
}

}  // namespace

util::Status SolveEquilibrium(const model::RobotModel& one_leg_robot,
                              const Eigen::VectorXd& k_local, const Eigen::VectorXd& q_cmd,
                              const Eigen::Vector3d& force_N, EquilibriumState* s) {
  model::RobotModel robot = one_leg_robot;  // stiffness of this evaluation
  model::LegModel& leg = robot.legs[0];
  const int nl = leg.num_links(), nj = leg.num_joints();
  for (int i = 0; i < nl; ++i) {
    leg.links[i].k_x_N_per_m = k_local[2 * i];
    leg.links[i].k_z_N_per_m = k_local[2 * i + 1];
  }
  for (int j = 0; j < nj; ++j) leg.joints[j].stiffness_Nm_per_rad = k_local[2 * nl + j];
  model::LegStaticsSolver solver(robot, 0);
  model::LegState state;
  model::LegStaticsSummary sum = solver.SolveForward(q_cmd, force_N, &state);
  if (!sum.converged)
    return util::Status(util::StatusCode::kNoConvergence,
                        "forward statics did not converge: " + sum.BriefReport());
  s->omega_m = state.deflection_m;
  s->q_actual_rad = state.q_actual_rad;
  // J^T F and H = K - d(J^T F)/dx at x*, from the model's exact second derivatives.
  model::LegDerivatives d;
  model::ComputeLegDerivatives(leg, robot.bending, s->q_actual_rad.data(), s->omega_m.data(),
                               &force_N, &d);
  s->JtF = d.J.transpose() * force_N;
  s->H = Eigen::MatrixXd(k_local.asDiagonal()) - Eigen::MatrixXd(d.H);
  return util::Status::Ok();
}

BenchCaseResidual::BenchCaseResidual(const model::RobotModel& robot, const BenchCase& c,
                                     const Eigen::MatrixXd& W)
    : robot_(OneLegRobot(robot, c.leg_index)), case_(c), W_(W) {
  FGC_CHECK((W.rows() == 3 || W.rows() == 6) && W.cols() == W.rows(),
            "bench case whitening must be 3x3 or 6x6");
  FGC_CHECK(c.leg_index >= 0 && c.q_cmd_rad.size() == robot.legs[c.leg_index].num_joints(),
            "case '" + c.name + "' not resolved against the robot");
  case_.leg_index = 0;
  num_entries_ = leg().num_deflections() + leg().num_joints();
}

}  // namespace detail

util::Expected<BenchPrediction> PredictBenchCase(const model::RobotModel& robot, const BenchCase& c,
                                                 const model::LegStaticsOptions& options) {
  FGC_CHECK(c.leg_index >= 0 && c.leg_index < robot.num_legs(), "case not resolved");
  model::LegStaticsSolver solver(robot, c.leg_index, options);
  BenchPrediction p;
  const Eigen::Vector3d* forces[2] = {&c.force_N, &c.reference_force_N};
  Eigen::Vector3d* feet[2] = {&p.body_p_foot_loaded_m, &p.body_p_foot_reference_m};
  Eigen::Matrix3d* rots[2] = {&p.body_R_foot_loaded, &p.body_R_foot_reference};
  const model::LegModel& leg = robot.legs[c.leg_index];
  for (int i = 0; i < 2; ++i) {
    model::LegState state;
    model::LegStaticsSummary s = solver.SolveForward(c.q_cmd_rad, *forces[i], &state);
    if (!s.converged)
      return util::Status(
          util::StatusCode::kNoConvergence,
          "case '" + c.name + "': forward statics did not converge: " + s.BriefReport());
    *feet[i] = state.body_p_foot_m;
    *rots[i] = model::BodyFootRotation<double>(leg, robot.bending, state.q_actual_rad.data(),
                                               state.deflection_m.data());
    p.iterations += s.iterations;
  }
  p.displacement_m = p.body_p_foot_loaded_m - p.body_p_foot_reference_m;
  p.rotation_rad = RotationVector<double>(
      Eigen::Matrix3d(p.body_R_foot_loaded * p.body_R_foot_reference.transpose()));
  return p;
}

ceres::CostFunction* MakeBenchCaseCost(const model::RobotModel& robot, const BenchCase& c,
                                       const Eigen::MatrixXd& whitening) {
  auto* functor = new detail::BenchCaseResidual(robot, c, whitening);
  const int n = functor->num_parameters();
  const int m = functor->num_residuals();
  // Stride 16 >= 2 * links + joints of usual legs: one pass of the functor per evaluation.
  auto* cost = new ceres::DynamicAutoDiffCostFunction<detail::BenchCaseResidual, 16>(functor);
  for (int i = 0; i < n; ++i) cost->AddParameterBlock(1);
  cost->SetNumResiduals(m);
  return cost;
}

}  // namespace fgc::calib
