#pragma once
// Offline FGC (paper Fig. 2): sample the gait (>= 1 instant per phase), run the
// compensation at each sample, hold dq with a zero-order hold until the next
// sample. Writers for CSV, JSON and a C header a microcontroller can include.
//
// CSV columns (one row per sample and leg; m = joints per leg):
//   sample, t_s, phase, leg, stance (1/0), dq1_rad..dqm_rad,
//   q_rigid1_rad..q_rigidm_rad, q_cmd1_rad..q_cmdm_rad, fx_N, fy_N, fz_N,
//   foot_rigid_x_m, foot_rigid_y_m, foot_rigid_z_m   (desired foot = rigid FK of q_rigid),
//   foot_cmd_x_m, foot_cmd_y_m, foot_cmd_z_m         (rigid FK of q_cmd: the
//                                                     compensated foot command)
// Body frame, SI units. Forces: surface on foot, body axes.

#include <string>
#include <vector>

#include "fgc/compensator.h"
#include "fgc/gait.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"

namespace fgc {

struct TableLegEntry {
  bool stance = false;
  Eigen::VectorXd dq_rad, q_rigid_rad, q_cmd_rad;
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d foot_rigid_m = Eigen::Vector3d::Zero();  // desired (rigid FK of q_rigid)
  Eigen::Vector3d foot_cmd_m = Eigen::Vector3d::Zero();    // rigid FK of q_cmd
};

struct TableSample {
  bool balanced = true;  // force QP balanced the load within tolerance
  double t_s = 0.0;
  int phase = 0;
  StanceSet stance;
  std::vector<TableLegEntry> legs;
};

struct CompensationTable {
  std::string robot_name;
  std::vector<std::string> leg_names;
  int num_joints = 0;  // per leg (all legs equal)
  GaitType gait = GaitType::kAmbling;
  double period_s = 0.0;
  bool fgc_enabled = true;
  bool online = false;               // rows are control ticks of an online replay
  std::vector<TableSample> samples;  // increasing t_s in [0, period)
  // One line per sample whose stance set cannot balance the load exactly
  // (the QP compromise was used), e.g. two-foot trot phases off the CoM.
  std::vector<std::string> warnings;

  // Zero-order hold: index of the sample in force at time t (periodic).
  int SampleAt(double t_s) const;
};

struct CompensationTableOptions {
  CompensatorOptions compensator;
  int samples_per_phase = 1;  // >= 1 sampling instants per gait phase
  // Online replay instead: run the compensator every tick_s over one cycle.
  bool online = false;
  double tick_s = 0.05;           // 20 Hz as the authors' gait thread
  util::Status Validate() const;  // names the field, the allowed range and the value
};

util::Expected<CompensationTable> BuildCompensationTable(const model::RobotModel& robot,
                                                         const Gait& gait,
                                                         const CompensationTableOptions& options);

std::string CompensationTableCsv(const CompensationTable& table);
std::string CompensationTableJson(const CompensationTable& table);
std::string CompensationTableCHeader(const CompensationTable& table);

}  // namespace fgc
