#pragma once
// Stiffness from walking logs (issue 17): what the IMU attitude of a robot
// walking on its climbing surface says about its stiffness, and how well the
// whole-robot sag model explains it. Method and limits: docs/calibration.md,
// "From walking logs".
//
// Model: at every gait phase the whole-robot sag (model::SolveSag) with the
// stance set of that phase, stance feet anchored at the gait's desired feet,
// legs at the rigid IK of those feet, plus -- for a log recorded with FGC --
// the zero-order-held offsets of the FGC table the controller ran (computed
// once from the table robot; they are commands, not a function of the robot's
// true stiffness). Quasi-static: no dynamics, no slip, instant load transfer.
//
// Measurement: the phase-resolved roll/pitch (and optionally yaw) of
// analysis::FoldAttitude, bin means with their sigmas. Prediction of a bin:
// the model averaged over the bin's sample window (shifted by the log's phase
// shift), turned by the IMU mounting yaw, plus the log's attitude offsets:
//   [roll, pitch]_pred = R(psi)^T [roll, pitch]_model + [roll_offset, pitch_offset]
//   yaw_pred           = yaw_model + yaw_offset + yaw_drift * mean_time_s
// with R(psi)^T v = (c v0 + s v1, -s v0 + c v1). Nuisance parameters per log:
// roll_offset, pitch_offset (rad; IMU mounting, or the rest posture the log
// was zeroed at -- indistinguishable), phase_shift (s: the gait clock at the
// detected onset), with fit_yaw yaw_offset and yaw_drift (rad/s, a correction
// to the analysis' yaw line); shared by all logs: mount_yaw (psi, rad; held
// unless fit_mount_yaw).
//
// Stiffness: the shared-scope parameters of calib/stiffness_parameters.h in
// log space. A walking log sees only combinations of them: the whitened
// Jacobian of the bins w.r.t. log(stiffness), with the nuisance columns
// projected out, is decomposed (SVD); without a prior only the directions
// whose log-scale std (1 / singular value, times sqrt(covariance scale)) is
// <= identifiable_max_rel_std are fitted (log theta = log theta_start + V c),
// the rest stay at the start robot's values. With a prior (a bench
// calibration) every parameter is fitted with a log-normal prior.
//
// Derivatives: w.r.t. the nuisance parameters analytic (the bin average of a
// piecewise-linear curve: d/dshift = (f(end) - f(start)) / width); w.r.t. the
// stiffness central differences of the whole predicted curve (relative step
// fd_log_step on log(parameter), sag solves converged to 1e-10 N): the sag
// solve is a 6-DoF Newton over all legs' statics and is not templated, as in
// calib/sag_prediction.h. Checked against independent finite differences in
// tests/calib/test_walk_fit.cpp.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "fgc/analysis/imu_log.h"
#include "fgc/analysis/phase_attitude.h"
#include "fgc/calib/identify.h"
#include "fgc/calib/stiffness_parameters.h"
#include "fgc/compensation_table.h"
#include "fgc/gait.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"
#include "fgc/util/units.h"

namespace fgc::calib {

// ---- Model attitude over one gait cycle ------------------------------------

struct WalkModelOptions {
  // How the FGC table of a log recorded with FGC was built (QP weight s = 500,
  // one sample per phase as in the paper, ceiling). Its climbing angle is the
  // sag solves' too.
  CompensationTableOptions table;
  // Sag solves per segment (interval of constant stance set and FGC sample):
  // both ends and interior points at most this far apart (s); the curve is
  // linear in between (the stance feet move slowly: <= 0.01 deg error at EF-I's
  // 3 mm/s, measured against 0.01 s spacing).
  double max_knot_spacing_s = 0.25;
  util::Status Validate() const;
};

// Body roll, pitch, yaw over [0, T): piecewise linear within each segment,
// discontinuous between segments (a stance-set change moves the body at once).
struct AttitudeCurve {
  struct Segment {
    double start_s = 0, end_s = 0;
    std::vector<double> t_s;  // knots, t_s.front() = start, t_s.back() = end (left limit)
    std::vector<Eigen::Vector3d> rpy_rad;  // model attitude at the knots
  };
  double period_s = 0;
  std::vector<Segment> segments;  // cover [0, T) in order
  // Value at t (periodic, right-continuous at segment boundaries).
  Eigen::Vector3d At(double t_s) const;
  // Mean over [a, b] (periodic, any a < b).
  Eigen::Vector3d Mean(double a_s, double b_s) const;
  // Integral over [0, t] for t in [0, T].
  Eigen::Vector3d IntegralTo(double t_s) const;
  // Max - min of the bin means over `bins` equal bins (the p2p a folded log shows).
  Eigen::Vector3d BinnedPeakToPeak(int bins) const;
  // Same knots, values scaled or combined (for derivative curves).
  AttitudeCurve Combine(double a, const AttitudeCurve& other, double b) const;

 private:
  friend class WalkModel;
  std::vector<std::vector<Eigen::Vector3d>> cumulative_;  // integral from 0 to each knot
  Eigen::Vector3d total_ = Eigen::Vector3d::Zero();
  void Finalize();
};

// The gait's sampled sag problems (const description); Predict() solves them
// for a robot's stiffness. The robot given to Predict must have the geometry
// of the one given to Create (only stiffness may differ).
class WalkModel {
 public:
  // `table_robot`: the robot the FGC table was computed with (default `robot`).
  static util::Expected<WalkModel> Create(const model::RobotModel& robot, const Gait& gait,
                                          const WalkModelOptions& options = {},
                                          const model::RobotModel* table_robot = nullptr);
  util::Expected<AttitudeCurve> Predict(const model::RobotModel& robot, bool fgc) const;

  const Gait& gait() const { return gait_; }
  const WalkModelOptions& options() const { return options_; }
  // Sag solves per predicted curve.
  int num_knots(bool fgc) const { return static_cast<int>(knots_[fgc ? 1 : 0].size()); }
  // Times in [0, T) where the stance set or the FGC offsets change.
  std::vector<double> Breakpoints(bool fgc) const;
  const CompensationTable& table() const { return table_; }

 private:
  struct Knot {
    int segment = 0;
    double t_s = 0;
    std::vector<bool> stance;
    std::vector<Eigen::Vector3d> anchors_m;
    std::vector<Eigen::VectorXd> q_cmd_rad[2];  // [0] No FGC (rigid IK), [1] FGC
  };
  WalkModel(const Gait& gait) : gait_(gait) {}
  Gait gait_;
  WalkModelOptions options_;
  CompensationTable table_;
  int num_legs_ = 0;
  std::vector<Knot> knots_[2];  // per condition (FGC adds the table's sample instants)
  std::vector<std::pair<double, double>> segments_[2];
};

// ---- Walking logs and the fit ---------------------------------------------

struct WalkLog {
  std::string name;  // file name (report key)
  bool fgc = false;  // recorded with FGC
  analysis::PhaseAttitude phases;
};

struct WalkFitOptions {
  WalkModelOptions model;
  RobustLoss loss = RobustLoss::kHuber;
  // Robust-loss scale: attitude error of a bin (deg) above which it counts
  // linearly (Huber) / logarithmically (Cauchy); per bin in whitened units by
  // the bin's mean sigma. Above cycle-to-cycle scatter (0.1-0.5 deg), below
  // the model's misfit on real logs (several deg), so outlying phases do not
  // decide the stiffness alone.
  double loss_scale_deg = 1.0;
  bool fit_stiffness = true;    // false: stiffness held (validation of a fitted robot)
  bool fit_yaw = false;         // also fit the yaw bins (yaw_offset, yaw_drift per log)
  bool fit_mount_yaw = false;   // fit the IMU mounting yaw psi (shared by all logs)
  double mount_yaw_rad = 0.0;   // psi when held; the start of its fit (the search covers 360 deg)
  bool fit_phase_shift = true;  // false: phase_shift held at 0 (the onset is gait time 0)
  bool fit_offsets = true;      // false: attitude offsets (and yaw drift) held at 0
  // Start search before Levenberg-Marquardt: phase shift over the whole cycle
  // (search_step_s) and, with fit_mount_yaw, psi in 15 deg steps; offsets in
  // closed form at each point; the best point starts the fit.
  bool search_start = true;
  double search_step_s = 0.05;
  // A stiffness direction is fitted (no prior) / identifiable when its
  // log-scale std is below this (0.05 = 5 %, the bench fit's rule).
  double identifiable_max_rel_std = 0.05;
  // Prior (WalkPrior): log-scale sigma of the parameters without their own.
  double prior_rel_sigma = 0.1;
  double max_chi2_per_dof = 4.0;         // fit_quality.ok
  bool scale_covariance_by_chi2 = true;  // covariance * max(1, chi2 / dof)
  double fd_log_step = 1e-3;             // central-difference step on log(stiffness)
  int max_iterations = 50;
  double function_tolerance = 1e-10, parameter_tolerance = 1e-10;
  util::Status Validate() const;  // names the field and the allowed range
};

// Log-normal prior on the stiffness (shared scope), e.g. from a bench fit.
struct WalkPrior {
  model::RobotModel robot;                // prior values (the fit starts from them)
  std::map<std::string, double> std_log;  // per parameter name; others prior_rel_sigma
  std::string source;                     // file, for the report
};

struct StiffnessCombination {
  double singular_value = 0.0;  // whitened Jacobian, nuisance projected out
  double log_std = 0.0;         // sqrt(covariance scale) / singular value
  bool identifiable = false;    // log_std <= identifiable_max_rel_std
  bool fitted = false;          // one of the fitted directions (no prior)
  std::vector<std::pair<std::string, double>> components;  // unit vector v, largest |v_i| first
  // Fitted change of sum_i v_i log(theta_i) from the start robot, and its std
  // (NaN when not fitted); the start-to-truth value when a truth is known.
  double shift_log = 0.0, shift_log_std = 0.0;
  double truth_shift_log = 0.0;
  bool has_truth = false;
};

struct WalkBinFit {
  double phase_centre_s = 0;
  Eigen::Vector3d measured_rad = Eigen::Vector3d::Zero();   // roll, pitch, yaw
  Eigen::Vector3d predicted_rad = Eigen::Vector3d::Zero();  // with the nuisance applied
  Eigen::Vector3d model_rad = Eigen::Vector3d::Zero();  // model alone (bin average, no nuisance)
  Eigen::Vector3d sigma_rad = Eigen::Vector3d::Zero();
};

struct WalkLogFit {
  std::string name;
  bool fgc = false;
  double period_s = 0;
  double roll_offset_rad = 0, pitch_offset_rad = 0, phase_shift_s = 0;
  // Yaw offset and total drift (analysis line + correction): fitted with fit_yaw, else the
  // closed-form least-squares values at the fit (report only, they do not enter chi2).
  double yaw_offset_rad = 0, yaw_drift_rad_s = 0;
  std::vector<WalkBinFit> bins;
  Eigen::Vector3d phase_rms_rad = Eigen::Vector3d::Zero();  // rms over bins of predicted - measured
  Eigen::Vector3d measured_p2p_rad = Eigen::Vector3d::Zero();  // max - min of the bin means
  Eigen::Vector3d predicted_p2p_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d correlation = Eigen::Vector3d::Zero();  // of predicted and measured bins per axis
  Eigen::Vector3d scatter_rms_rad = Eigen::Vector3d::Zero();  // rms of the bin sigmas
};

struct WalkFitSummary {
  bool converged = false;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;  // Ceres cost (robustified)
  double chi2 = 0.0;
  int dof = 0;
  double covariance_scale = 1.0;
  int fitted_stiffness_directions = 0;  // no prior: combinations fitted; prior: parameters
  bool prior = false;
  int model_evaluations = 0;  // predicted curves (each = one sag solve per knot)
  double solve_time_s = 0.0;
  std::string message;
  std::string BriefReport() const;
};

struct WalkFitResult {
  model::RobotModel fitted;
  // Stiffness (value in SI, log-parameterised: std = value * std_log) first,
  // then the nuisance parameters (linear: value, std, ci95 in the unit named:
  // deg, s, deg/min; std_log NaN).
  std::vector<ParameterEstimate> parameters;
  std::vector<StiffnessCombination> combinations;  // all stiffness directions, largest first
  std::vector<WalkLogFit> logs;
  Eigen::Vector3d phase_rms_rad = Eigen::Vector3d::Zero();  // pooled over the logs' bins
  FitQuality fit_quality;  // components "roll", "pitch", "yaw"; case "<log>@<phase> s"
  WalkFitSummary summary;
  std::vector<std::string> warnings;
};

// Fits `logs` (folded, each with its condition) with the model of `model` for
// the stiffness of `initial` (start; geometry of `model`'s robot). `prior`:
// bench calibration (optional); `truth`: fills ParameterEstimate::truth and
// the combinations' truth_shift_log (synthetic checks).
util::Expected<WalkFitResult> FitWalk(const model::RobotModel& initial, const WalkModel& model,
                                      const std::vector<WalkLog>& logs,
                                      const WalkFitOptions& options,
                                      const WalkPrior* prior = nullptr,
                                      const model::RobotModel* truth = nullptr);

namespace detail {
// The fit's whitened bin residuals (rows: logs in order, bins, axes roll, pitch[, yaw]) at
// the stiffness of `robot` and `nuisance` = per log [roll_offset, pitch_offset,
// (yaw_offset,) phase_shift, (yaw_drift)] then mount_yaw (SI; yaw entries with fit_yaw),
// and with J != nullptr the Jacobian the cost functions give Ceres: columns
// d r / d log(theta) of the shared stiffness parameters (P, central differences), then
// d r / d nuisance (analytic). For the derivative test.
util::Status WalkResiduals(const model::RobotModel& robot, const WalkModel& model,
                           const std::vector<WalkLog>& logs, const WalkFitOptions& options,
                           const std::vector<double>& nuisance, Eigen::VectorXd* r,
                           Eigen::MatrixXd* J = nullptr);
}  // namespace detail

// ---- Synthetic walking log with ground truth --------------------------------

struct SyntheticWalkOptions {
  bool fgc = false;
  double rest_s = 5.0;  // at rest before walking (attitude 0: the model's nominal pose)
  int cycles = 4;       // complete cycles (the walk lasts cycles + 0.6 periods)
  double rest_after_s = 2.0;
  double sample_rate_hz = 100.0;
  // The IMU output is the mean attitude over each sample interval (an output
  // filter; a step of the model becomes a one-sample ramp) plus white noise.
  double noise_rad = 0.05 * util::kRadPerDeg;
  double gyro_noise_rad_s = 0.3 * util::kRadPerDeg;
  double start_phase_s = 0.3;   // gait time when the walk starts (inside RF's swing)
  double clock_jitter_s = 0.0;  // per-cycle random offset of the gait clock (std, s)
  // IMU mounting: offsets added to every logged roll/pitch (rest included), yaw turns them.
  double mount_roll_rad = 0.0, mount_pitch_rad = 0.0, mount_yaw_rad = 0.0;
  double yaw_drift_rad_s = 0.0;
  std::uint64_t seed = 1;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct SyntheticWalkTruth {
  double walk_start_s = 0;             // log time of the first gait sample
  std::vector<double> clock_offset_s;  // per cycle (jitter)
  // The phase shift a fit of this log should find, given its detected onset:
  // start_phase + mean clock offset of the analysed cycles + onset - walk_start... see .cpp.
  double PhaseShift(double detected_onset_s, int cycles) const;
  double start_phase_s = 0;
};

// Plain-layout ImuLog (angles and gyro) of the model walking with `truth`.
util::Expected<analysis::ImuLog> SimulateWalkingLog(const WalkModel& model,
                                                    const model::RobotModel& truth,
                                                    const SyntheticWalkOptions& options,
                                                    SyntheticWalkTruth* info = nullptr);

}  // namespace fgc::calib
