#pragma once
// Experiment design for bench tests: greedy selection, from a grid of leg
// configurations x load directions, of the cases that make the stiffness
// parameters that will be fitted identifiable -- the link EI always, the joint
// stiffnesses as `joints` says (auto: those the candidate set can identify).
// The criterion is the smallest singular value of the scaled sensitivity
// matrix S (rows: displacement components divided by the displacement sigma
// and, with `rotation`, foot rotation-vector components divided by the
// rotation sigma; columns: d/d log(parameter) of every fitted parameter), i.e.
// the worst-determined direction's log-scale std is 1/s_min. Before S has full
// rank the log-determinant of S^T S + I picks the case that adds the most new
// information. Parameters that are not fitted are held at the robot's values
// (known), so they do not enter S.

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fgc/calib/experiment.h"
#include "fgc/calib/identify.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"

namespace fgc::calib {

struct PlanOptions {
  std::string leg = "LF";  // leg on the bench
  int num_cases = 24;      // cases to select
  double mass_kg = 0.1;    // hung mass per case (kg); force = mass * g along the direction
  double gravity_mps2 = 9.81;
  double sigma_mm = 0.05;  // expected per-axis displacement noise (mm)
  // Foot rotation measured too (rotation vector of the last link's tip frame,
  // e.g. from the foot tag's orientation): adds 3 rows per case, per-axis
  // noise sigma_deg (deg). The planned experiment gets default_sigma_deg = sigma_deg.
  bool rotation = true;
  double sigma_deg = 0.05;
  // Which joint stiffnesses the calibration will fit, hence which parameters
  // the design must determine: fix -> none, fit -> all, auto (default) -> each
  // joint whose predicted relative std, with the information of ALL candidates
  // scaled to num_cases / candidates (an average design of the planned size),
  // is <= IdentifyOptions::identifiable_max_rel_std (the rule `fgc calibrate
  // --joints auto` applies to the data; worst joint dropped first). EF-I's
  // 3e4 N m/rad servos -> links only; 1-10 N m/rad hobby servos -> all joints.
  JointTreatment joints = JointTreatment::kAuto;
  // Candidate configurations: a grid of grid_points per joint over
  // q_nominal +- joint_range_rad (clipped to the joint limits).
  int grid_points = 5;
  double joint_range_rad = 0.6;
  // Candidate load directions (body axes); default: +-x, +-y, +-z.
  std::vector<Eigen::Vector3d> directions;
  double max_displacement_mm =
      20.0;  // reject candidates that deflect more (nonlinear, tag out of view)
  double min_foot_height_m =
      -1.0;  // reject configurations with foot z above this (body frame); -1 = off
  // Extra feasibility test of a candidate (e.g. the foot tag stays in the camera view); empty =
  // all.
  std::function<bool(const BenchCase&)> accept;
  bool progress = true;  // util::Progress bar on a terminal (false: never)
  util::Status Validate() const;
};

struct PlannedCase {
  BenchCase config;  // q_cmd, load (no measurement)
  Eigen::Vector3d predicted_displacement_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d predicted_rotation_rad = Eigen::Vector3d::Zero();  // rotation vector of dR
  double min_singular_value_after = 0.0;  // criterion (fitted parameters) after adding this case
};

// Relative std = std of log(parameter) from the planned cases' Fisher
// information (data only, no prior), first order at the robot's values.
struct PlanSummary {
  int candidates = 0;                        // feasible candidates evaluated
  int rejected = 0;                          // infeasible / too large deflection
  std::vector<std::string> parameter_names;  // link parameters (link1.EI_x, link1.EI_z, ...)
  Eigen::VectorXd singular_values;           // of the final S (fitted columns)
  double condition_number = 0.0;
  Eigen::VectorXd predicted_rel_std;  // per link parameter, when the fitted set is fitted
  std::vector<double> joint_rel_std;  // every joint if ALL parameters were fitted (identifiability)
  std::vector<std::string> joint_names;  // q1.stiffness, ... (all joints of the leg)
  // What the design is for: every fitted parameter (links, then the fitted
  // joints) and its predicted relative std; names as in the calibration report.
  std::vector<std::string> fitted_names;
  Eigen::VectorXd fitted_rel_std;
  std::vector<bool> joint_fitted;  // per joint (order of joint_names)
  // The auto criterion per joint: relative std with the information of all
  // candidates scaled to num_cases / candidates (NaN unless joints = auto).
  std::vector<double> joint_rel_std_all_candidates;
  bool rotation = false;  // rotation rows were part of the design
  double seconds = 0.0;
  std::string BriefReport() const;
};

struct ExperimentPlan {
  Experiment experiment;  // skeleton: cases without measurements
  std::vector<PlannedCase> cases;
  PlanSummary summary;
};

util::Expected<ExperimentPlan> PlanExperiment(const model::RobotModel& robot,
                                              const PlanOptions& options);

// The plan as `fgc plan-experiment --json` prints it (without "out"): candidates, rejected,
// condition_number, singular_values, predicted_rel_std {link parameter: ...},
// joint_rel_std_if_fitted {joint: ...}, fitted_parameters {name: ...}, rotation, joints,
// auto_joint_rel_std (joints = auto only) and cases [{name, q_cmd_rad, force_N,
// predicted_displacement_mm, predicted_rotation_deg, min_singular_value_after}].
nlohmann::json PlanJson(const ExperimentPlan& plan, const PlanOptions& options);

// Whitened sensitivity of one case w.r.t. the log of the leg's local stiffness
// entries [EI_x(l0), EI_z(l0), ..., k_q(j0), ...], at the robot's values: rows
// 0-2 displacement / sigma_m; with `rotation` also rows 3-5, the rotation
// vector of dR (rad, body axes) / sigma_rad. Also returns the predicted
// displacement and (optional, with `rotation`) rotation.
util::Status CaseSensitivity(const model::RobotModel& robot, const BenchCase& c, double sigma_m,
                             bool rotation, double sigma_rad, Eigen::MatrixXd* S,
                             Eigen::Vector3d* displacement_m,
                             Eigen::Vector3d* rotation_rad = nullptr);
// Displacement rows only (3 x entries).
util::Status CaseSensitivity(const model::RobotModel& robot, const BenchCase& c, double sigma_m,
                             Eigen::MatrixXd* S, Eigen::Vector3d* displacement_m);

}  // namespace fgc::calib
