#pragma once
// Stiffness identification from bench load tests (Ceres): fits link EI (per
// link and bending direction) and optionally joint stiffness so that the
// compliant model's forward statics reproduces the measured foot
// displacements. Method, loss scale, covariance and identifiability rules:
// docs/calibration.md.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fgc/calib/experiment.h"
#include "fgc/calib/stiffness_parameters.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"

namespace fgc::calib {

enum class RobustLoss { kNone, kHuber, kCauchy };
const char* ToString(RobustLoss l);
bool FromString(const std::string& s, RobustLoss* out);

// How joint (servo) stiffness is treated. EF-I's 3e4 N m/rad joints move the
// foot by ~1e-6 m under bench loads: no mm-level video can identify them;
// hobby servos (1-10 N m/rad) move it by millimetres and must be fitted.
enum class JointTreatment {
  kAuto,  // fit each joint the data identify (no prior), hold the others at the
          // input value (default); never fails because of a joint
  kFix,   // hold every joint at the input robot's value
  kFit,   // fit every joint with a log-normal prior around the input value (joint_prior_rel_sigma)
};
const char* ToString(JointTreatment t);
bool FromString(const std::string& s, JointTreatment* out);

struct IdentifyOptions {
  ParameterScope scope = ParameterScope::kShared;  // one set for all (identical) legs
  JointTreatment joints = JointTreatment::kAuto;
  double joint_prior_rel_sigma = 1.0;  // kFit: 1-sigma of log(k_q) around the input (0 = no prior)
  RobustLoss loss = RobustLoss::kHuber;
  // Robust-loss scale (mm of displacement error): errors above it count
  // linearly (Huber) / logarithmically (Cauchy). Well above tracking noise
  // (~0.01-0.1 mm) so inliers stay in the quadratic zone and the covariance holds.
  double loss_scale_mm = 0.5;
  // Section/material prior weight; < 0 = the experiment file's priors.weight.
  double prior_weight = -1.0;
  // Scale the covariance by max(1, chi^2 / dof) (sigma of the measurements
  // underestimated -> wider intervals; never narrower than the stated sigma).
  bool scale_covariance_by_chi2 = true;
  // A parameter is identifiable when its standard deviation on the log scale
  // (= relative std) from the data alone is below this.
  double identifiable_max_rel_std = 0.05;
  // Start Levenberg-Marquardt from the small-load linear solve of the bench
  // cases (compliances c = 1/k, non-negative least squares); parameters the
  // linear solve cannot see start at the input value. Off: start at the input.
  bool linear_start = true;
  // Linear-start values with a larger relative std than this are not used.
  double linear_start_max_rel_std = 0.25;
  // Fit quality: ok when chi^2 / dof <= this (residuals ~2x the stated sigma).
  double max_chi2_per_dof = 4.0;
  // When the fit is poor and joints were held, refit with them free and report the drop.
  bool diagnose = true;
  // Cases whose covariance has a static tag-bias part (video measurements:
  // BenchCase::measurement_static_cov_m2 / rotation_static_cov_rad2): rescale
  // that part by factors estimated from the residuals, one for the
  // displacement rows and one for the rotation rows, such that each kind's
  // chi^2 equals its share of the dof (method of moments; refit, up to
  // static_bias_iterations times). The factors stay within [0, max_static_bias_scale].
  bool estimate_static_bias = true;
  double max_static_bias_scale = 4.0;
  int static_bias_iterations = 4;
  int max_iterations = 100;           // Levenberg-Marquardt iterations
  double function_tolerance = 1e-12;  // relative cost change to stop
  double parameter_tolerance = 1e-10;
  util::Status Validate() const;  // names the field and the allowed range
};

struct ParameterEstimate {
  std::string name, unit;
  double value = 0.0;            // fitted (or held) value
  double initial = 0.0;          // input robot's value
  double start = 0.0;            // where Levenberg-Marquardt started (linear solve or input)
  bool start_from_data = false;  // `start` came from the linear solve
  bool fixed = false;            // not fitted (held at the input value)
  double std = 0.0;              // first-order std in `unit` (value * std_log); NaN when fixed
  double std_log = 0.0;          // std of log(value)
  double ci95_low = 0.0, ci95_high = 0.0;  // exp(log v -+ 1.96 std_log); NaN when fixed
  double data_rel_std = 0.0;               // relative std from the data alone (identifiability)
  bool identifiable = false;
  bool has_prior = false;  // a section/material or joint prior informs it (value may come from it)
  std::optional<double> truth;
  double k_N_per_m = 0.0;  // links: tip stiffness 3 EI / L^3 of the first leg it applies to
  std::string note;        // how to read std/ci95 when not the usual marginal (walking fit)
};

struct CaseFit {
  std::string name, leg;
  Eigen::Vector3d measured_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d predicted_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_m = Eigen::Vector3d::Zero();  // sqrt(diag(cov))
  // Rotation rows (rotation vector of dR, body axes, rad) when the case has them.
  bool has_rotation = false;
  Eigen::Vector3d measured_rotation_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d predicted_rotation_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_rotation_rad = Eigen::Vector3d::Zero();
  double whitened_norm = 0.0;  // |W (pred - meas)|, in sigmas
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
};

// Does the model explain the measurements? chi^2 of the whitened residuals
// (no robust loss) against dof = residuals - fitted parameters.
struct FitQuality {
  double chi2 = 0.0;
  int dof = 0;
  double chi2_per_dof = 0.0;
  double p_value = 1.0;  // P(chi^2_dof >= chi2): small = residuals too large for the stated sigma
  bool ok = true;        // chi2_per_dof <= IdentifyOptions::max_chi2_per_dof
  struct Component {
    std::string name;       // case name
    std::string component;  // dx, dy, dz (displacement), rx, ry, rz (rotation), droll...
    double whitened = 0.0;  // residual / sigma
  };
  std::vector<Component> worst;  // largest |whitened residual| first (up to 5)
  // Refit with the held joints free (diagnosis of a poor fit): chi2/dof before
  // and after; NaN when not tried.
  double chi2_per_dof_joints_free = std::numeric_limits<double>::quiet_NaN();
  std::string diagnosis;  // one line: the likely cause, or empty
};

// Fit of one sag case: body pose change [dx, dy, dz (m); droll, dpitch, dyaw (rad)].
struct SagCaseFit {
  std::string name;
  double climbing_angle_rad = 0.0, payload_kg = 0.0, reference_payload_kg = 0.0;
  Eigen::Matrix<double, 6, 1> measured = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> predicted = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Zero();
  double whitened_norm = 0.0;
};

struct SensitivityDirection {
  double singular_value = 0.0;  // of the whitened Jacobian w.r.t. log parameters
  double rel_std = 0.0;         // 1 / singular value (log-scale std along the direction)
  std::vector<std::pair<std::string, double>> components;  // largest first
};

struct IdentifySummary {
  bool converged = false;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;  // Ceres cost (0.5 sum r^2, robustified)
  double chi2 = 0.0;                            // sum of squared whitened measurement residuals
  int dof = 0;                                  // residuals - fitted parameters
  double covariance_scale = 1.0;
  double rms_residual_mm = 0.0;  // bench displacements and sag translations
  // Estimated static-bias scale factors (1 = as the measurement stated them;
  // estimated = some case carried a static part and the estimation was on).
  bool static_bias_estimated = false;
  double static_bias_scale_displacement = 1.0;
  double static_bias_scale_rotation = 1.0;
  double solve_time_s = 0.0;
  std::string message;
  std::string BriefReport() const;
};

struct IdentifyResult {
  model::RobotModel fitted;
  std::vector<ParameterEstimate> parameters;
  std::vector<std::string> free_names;  // order of `correlation`
  Eigen::MatrixXd correlation;
  std::vector<SensitivityDirection> directions;  // all parameters, data only
  std::vector<std::string> warnings;
  std::vector<CaseFit> cases;
  std::vector<SagCaseFit> sag_cases;
  FitQuality fit_quality;
  IdentifySummary summary;
};

// `experiment` must be resolved (ResolveExperiment) against `initial`, and
// every case must carry a measurement. `truth` (optional) fills
// ParameterEstimate::truth.
util::Expected<IdentifyResult> Identify(const model::RobotModel& initial,
                                        const Experiment& experiment,
                                        const IdentifyOptions& options = {},
                                        const model::RobotModel* truth = nullptr);

// Whitening matrix of a case: W with W^T W = cov^-1, 3x3 (displacement, 1/m;
// cov = the case's, or default_sigma_mm^2 I) or 6x6 block-diagonal when the case
// has a rotation (rotation rows 1/rad; cov = the case's, or default_sigma_deg^2 I).
Eigen::MatrixXd CaseWhitening(const Experiment& experiment, const BenchCase& c);

// Regularised upper incomplete gamma Q(a, x) = Gamma(a, x) / Gamma(a); the
// chi-square survival function is Q(dof / 2, chi2 / 2).
double RegularizedGammaQ(double a, double x);

namespace detail {
// Sets glog up once, quietly, unless the host program did (Ceres logs through glog).
void QuietCeresLogging();
}  // namespace detail

// InvalidArgument naming the fitted parameters that are neither identifiable from the data nor
// held by a prior (the CLI and the Python binding refuse to write such a fit unless asked:
// `--allow-unidentifiable`), with the cause: a poor experiment, or a model that does not fit.
util::Status CheckIdentifiable(const std::string& experiment_path, const Experiment& experiment,
                               const IdentifyOptions& options, const IdentifyResult& result);

}  // namespace fgc::calib
