#pragma once
// Whole-robot sag test (experiment type 2 of issue 5): the robot hangs on an
// inclined or inverted surface with its stance feet anchored, legs at their
// command angles, and known payloads on the body. The measured quantity is the
// body pose change between the reference (lighter) and the loaded payload, in
// the surface (= nominal body) frame: translation (m) and roll/pitch/yaw
// difference (rad). The prediction is model::SolveSag for both payloads.
//
// Derivatives: the sag solve is a 6-DoF Newton over the body pose with every
// stance leg's forward statics inside; it is not templated, so the Ceres
// residual uses CENTRAL finite differences on the log-parameters
// (ceres::DynamicNumericDiffCostFunction, relative step `kSagLogStep`), with
// the sag solve converged to 1e-10 N so the difference quotient is not noise.
// Checked against an independent finite difference of PredictSagCase in
// tests/calib/test_sag_experiment.cpp.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <vector>

#include "fgc/calib/experiment.h"
#include "fgc/calib/stiffness_parameters.h"
#include "fgc/model/robot_model.h"
#include "fgc/model/robot_sag.h"
#include "fgc/util/status.h"

namespace fgc::calib {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct SagPrediction {
  model::SagResult reference, loaded;
  // [dx, dy, dz (m); droll, dpitch, dyaw (rad)], loaded - reference, surface frame.
  Vector6d pose_change = Vector6d::Zero();
};

// Options of the sag solves inside the fit (tighter than the model's default
// so that central differences of the pose are clean).
model::SagOptions SagFitOptions(double climbing_angle_rad);

// Double-precision prediction of one resolved sag case.
util::Expected<SagPrediction> PredictSagCase(const model::RobotModel& robot, const SagCase& c);

// Whitening (6x6, 1/m and 1/rad): diag(1 / sigma).
Eigen::Matrix<double, 6, 6> SagCaseWhitening(const Experiment& experiment, const SagCase& c);

// Parameter indices (into `params`) that the case's stance legs depend on, in
// the order of the cost function's parameter blocks.
std::vector<int> SagCaseParameters(const model::RobotModel& robot,
                                   const std::vector<StiffnessParameter>& params, const SagCase& c);

namespace detail {
constexpr double kSagLogStep = 1e-3;  // central-difference step on log(parameter) (relative)

// r = W (pose_change_pred - pose_change_meas); blocks: one log-parameter each
// (params[idx[k]]), written into a copy of the robot before the solves.
class SagCaseResidual {
 public:
  SagCaseResidual(const model::RobotModel& robot, const std::vector<StiffnessParameter>& params,
                  const std::vector<int>& idx, const SagCase& c,
                  const Eigen::Matrix<double, 6, 6>& W);
  bool operator()(double const* const* log_params, double* residual) const;

 private:
  model::RobotModel robot_;
  std::vector<StiffnessParameter> block_params_;
  SagCase case_;
  Eigen::Matrix<double, 6, 6> W_;
};
}  // namespace detail

// Cost function (6 residuals, one size-1 block per SagCaseParameters entry).
ceres::CostFunction* MakeSagCaseCost(const model::RobotModel& robot,
                                     const std::vector<StiffnessParameter>& params,
                                     const std::vector<int>& idx, const SagCase& c,
                                     const Eigen::Matrix<double, 6, 6>& whitening);

}  // namespace fgc::calib
