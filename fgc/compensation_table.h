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
  // The rest of the gait, for the firmware header's macros (Gait's resolved values).
  double duty_factor = 0.0;
  double body_velocity_mps = 0.0;
  double stroke_m = 0.0;
  double step_height_m = 0.0;
  double swing_duration_s = 0.0;
  std::vector<double> swing_start_s;  // per leg index, in [0, period)
  int num_phases = 0;
  int samples_per_phase = 0;  // 0 for an online replay
  double tick_s = 0.0;        // online replay tick; 0 for a sampled table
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
  bool progress = true;           // util::Progress bar on a terminal (false: never)
  util::Status Validate() const;  // names the field, the allowed range and the value
};

util::Expected<CompensationTable> BuildCompensationTable(const model::RobotModel& robot,
                                                         const Gait& gait,
                                                         const CompensationTableOptions& options);

std::string CompensationTableCsv(const CompensationTable& table);
std::string CompensationTableJson(const CompensationTable& table);

// The C header for a microcontroller (docs/fgc.md "Firmware header"): gait macros, the arrays,
// and `static inline int fgc_offsets_at(double t_s, fgc_offset_t* out)`, the zero-order hold.
struct CHeaderOptions {
  // Offsets in degrees (array fgc_dq_deg) instead of radians (fgc_dq_rad). Default radians.
  bool degrees = false;
  // Offsets as int16 fixed point: offset = value * FGC_OFFSET_SCALE (kInt16ScaleRad rad or
  // kInt16ScaleDeg deg per count, so any |offset| <= pi fits). Default float.
  bool int16 = false;
  // Recorded as FGC_ROBOT_FILE_SHA256 / FGC_TOOL_VERSION when not empty (default: left out).
  std::string robot_file_sha256;  // util::Sha256Hex of the robot file's bytes
  std::string tool_version;
};
constexpr double kInt16ScaleRad = 1e-4;  // rad per count: +-3.2767 rad
constexpr double kInt16ScaleDeg = 1e-2;  // deg per count: +-327.67 deg

// InvalidArgument naming sample, leg and joint when an int16 offset does not fit.
util::Expected<std::string> CompensationTableCHeader(const CompensationTable& table,
                                                     const CHeaderOptions& options);
// Float radians, no hash or version.
std::string CompensationTableCHeader(const CompensationTable& table);

}  // namespace fgc
