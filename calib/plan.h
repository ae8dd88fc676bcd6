#pragma once
// Experiment design for bench tests: greedy selection, from a grid of leg
// configurations x load directions, of the cases that make the link
// stiffness parameters identifiable. The criterion is the smallest singular
// value of the scaled sensitivity matrix S (rows: displacement components
// divided by the measurement sigma; columns: d/d log(EI) of every link
// parameter), i.e. the worst-determined direction's log-scale std is 1/s_min.
// Before S has full rank the log-determinant of S^T S + I picks the case
// that adds the most new information.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "calib/experiment.h"
#include "model/robot_model.h"
#include "model/util/status.h"

namespace fgc::calib {

struct PlanOptions {
  std::string leg = "LF";  // leg on the bench
  int num_cases = 24;      // cases to select
  double mass_kg = 0.1;    // hung mass per case (kg); force = mass * g along the direction
  double gravity_mps2 = 9.81;
  double sigma_mm = 0.05;  // expected per-axis displacement noise (mm)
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
  util::Status Validate() const;
};

struct PlannedCase {
  BenchCase config;  // q_cmd, load (no measurement)
  Eigen::Vector3d predicted_displacement_m = Eigen::Vector3d::Zero();
  double min_singular_value_after = 0.0;  // criterion after adding this case
};

struct PlanSummary {
  int candidates = 0;                        // feasible candidates evaluated
  int rejected = 0;                          // infeasible / too large deflection
  std::vector<std::string> parameter_names;  // link parameters (columns of S)
  Eigen::VectorXd singular_values;           // of the final S
  double condition_number = 0.0;
  Eigen::VectorXd predicted_rel_std;  // per parameter, log scale
  std::vector<double> joint_rel_std;  // joints if they were fitted too (identifiability check)
  std::vector<std::string> joint_names;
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

// Whitened sensitivity (3 x entries) of one case's displacement w.r.t. the
// log of the leg's local stiffness entries [EI_x(l0), EI_z(l0), ..., k_q(j0), ...],
// at the robot's values; also returns the predicted displacement.
util::Status CaseSensitivity(const model::RobotModel& robot, const BenchCase& c, double sigma_m,
                             Eigen::MatrixXd* S, Eigen::Vector3d* displacement_m);

}  // namespace fgc::calib
