#include "fgc/calib/sag_prediction.h"
#include "fgc/util/units.h"

#include <cmath>
#include <limits>
#include <set>

namespace fgc::calib {

model::SagOptions SagFitOptions(double climbing_angle_rad) {
  model::SagOptions o;
  o.climbing_angle_rad = climbing_angle_rad;
  o.tolerance =
      1e-10;  // N, N m (the model default): ~3e-13 m of pose, far below the difference step
  o.max_iterations = 100;
  return o;
}

util::Expected<SagPrediction> PredictSagCase(const model::RobotModel& robot, const SagCase& c) {
  FGC_CHECK(static_cast<int>(c.q_cmd_rad.size()) == robot.num_legs(),
            "sag case '" + c.name + "' is not resolved against the robot");
  model::SagProblem pb;
  pb.q_cmd_rad = c.q_cmd_rad;
  pb.stance.assign(robot.num_legs(), false);
  for (int l : c.stance_indices) pb.stance[l] = true;
  const model::SagOptions o = SagFitOptions(c.climbing_angle_rad);
  SagPrediction out;
  pb.payload_kg = c.reference_payload_kg;
  util::Expected<model::SagResult> r = model::SolveSag(robot, pb, o);
  FGC_RETURN_IF_ERROR(r);
  out.reference = r.value();
  pb.payload_kg = c.payload_kg;
  r = model::SolveSag(robot, pb, o);
  FGC_RETURN_IF_ERROR(r);
  out.loaded = r.value();
  out.pose_change.head<3>() = out.loaded.nominal_p_body_m - out.reference.nominal_p_body_m;
  out.pose_change.tail<3>() = out.loaded.rpy_rad - out.reference.rpy_rad;
  return out;
}

Eigen::Matrix<double, 6, 6> SagCaseWhitening(const Experiment& ex, const SagCase& c) {
  Vector6d s;
  s.head<3>() =
      c.sigma_translation_m.value_or(Eigen::Vector3d::Constant(ex.default_sigma_mm * 1e-3));
  s.tail<3>() = c.sigma_rotation_rad.value_or(
      Eigen::Vector3d::Constant(ex.default_sigma_deg * util::kRadPerDeg));
  return s.cwiseInverse().asDiagonal();
}

std::vector<int> SagCaseParameters(const model::RobotModel& robot,
                                   const std::vector<StiffnessParameter>& params,
                                   const SagCase& c) {
  std::set<int> s;
  for (int l : c.stance_indices) {
    const model::LegModel& leg = robot.legs[l];
    for (int e = 0; e < leg.num_deflections() + leg.num_joints(); ++e) {
      const int i = FindParameter(params, l, e, leg.num_links());
      FGC_CHECK(i >= 0, "no parameter for an entry of leg " + leg.name);
      s.insert(i);
    }
  }
  return {s.begin(), s.end()};
}

namespace detail {

SagCaseResidual::SagCaseResidual(const model::RobotModel& robot,
                                 const std::vector<StiffnessParameter>& params,
                                 const std::vector<int>& idx, const SagCase& c,
                                 const Eigen::Matrix<double, 6, 6>& W)
    : robot_(robot), case_(c), W_(W) {
  for (int i : idx) block_params_.push_back(params[i]);
}

bool SagCaseResidual::operator()(double const* const* log_params, double* residual) const {
  model::RobotModel r = robot_;
  for (std::size_t k = 0; k < block_params_.size(); ++k)
    SetParameterValue(block_params_[k], std::exp(log_params[k][0]), &r);
  util::Expected<SagPrediction> p = PredictSagCase(r, case_);
  if (!p.ok()) return false;  // Ceres rejects the step
  const Vector6d e = W_ * (p.value().pose_change - case_.measured_pose_change);
  for (int i = 0; i < 6; ++i) residual[i] = e[i];
  return true;
}

}  // namespace detail

ceres::CostFunction* MakeSagCaseCost(const model::RobotModel& robot,
                                     const std::vector<StiffnessParameter>& params,
                                     const std::vector<int>& idx, const SagCase& c,
                                     const Eigen::Matrix<double, 6, 6>& whitening) {
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = detail::kSagLogStep;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<detail::SagCaseResidual, ceres::CENTRAL>(
      new detail::SagCaseResidual(robot, params, idx, c, whitening), ceres::TAKE_OWNERSHIP, nd);
  for (std::size_t k = 0; k < idx.size(); ++k) cost->AddParameterBlock(1);
  cost->SetNumResiduals(6);
  return cost;
}

}  // namespace fgc::calib
