#pragma once
// Prediction of the body attitude over a gait cycle with the whole-robot sag
// model (model::SolveSag): at every tick the stance feet are anchored at the
// gait's desired positions (nominal body frame), the legs hold their commands
// (rigid IK of the desired feet, plus the zero-order-held FGC offsets of the
// table when FGC is on), and gravity settles the body. Also the analogue of
// the paper's Fig. comp(b): z-compensation of the stance legs vs D_m.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fgc/compensation_table.h"
#include "fgc/gait.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"

namespace fgc {

struct SimulationOptions {
  CompensationTableOptions table;  // how the FGC table is built (samples per phase, QP ...)
  double tick_s = 0.05;            // prediction grid (s)
  // false: only the uncompensated robot is predicted (no FGC table is built); the FGC
  // columns and peak-to-peak values repeat the No-FGC ones.
  bool fgc_enabled = true;
  bool progress = true;  // bar on a terminal (false: never); the table's bar: table.progress
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct SimulationRow {
  double t_s = 0.0;
  int phase = 0;
  std::string stance;
  // [0] No FGC, [1] FGC
  Eigen::Vector3d rpy_rad[2];
  Eigen::Vector3d com_offset_m[2];
};

struct SimulationResult {
  std::vector<SimulationRow> rows;
  // Peak-to-peak over the cycle, [0] No FGC, [1] FGC (rad, m).
  double roll_p2p_rad[2] = {0, 0};
  double pitch_p2p_rad[2] = {0, 0};
  double com_z_p2p_m[2] = {0, 0};
  std::string BriefReport() const;
  std::string Csv() const;  // t_s,phase,stance,roll_nofgc_deg,pitch_nofgc_deg,com_dz_nofgc_mm,...
};

// Peak-to-peak summary: {"no_fgc": {roll_p2p_deg, pitch_p2p_deg, com_z_p2p_mm}, "fgc": {...}}.
nlohmann::json ToJson(const SimulationResult& result);

util::Expected<SimulationResult> SimulateGait(const model::RobotModel& robot, const Gait& gait,
                                              const SimulationOptions& options);

struct SweepOptions {
  CompensatorOptions compensator;  // s is overridden per curve
  std::vector<double> s_values = {1.0, 10.0, 100.0, 500.0};
  double dm_min_m = -0.03, dm_max_m = 0.03;  // D_m range (m)
  int num_points = 61;
  std::string swing_leg = "LF";   // the paper's example
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct SweepRow {
  double s = 0.0;
  double dm_m = 0.0;
  std::string leg;
  double dz_m = 0.0;  // foot_cmd_z - foot_target_z (+ = towards the body)
  double fz_N = 0.0;
};

// D_m: x of the CoM relative to the midpoint of the stance diagonal (with LF
// swinging: the RF-LH diagonal, whose midpoint is the body centre at the
// nominal feet); the feet are the nominal feet shifted by -D_m in x.
util::Expected<std::vector<SweepRow>> SweepCompensation(const model::RobotModel& robot,
                                                        const SweepOptions& options);
std::string SweepCsv(const std::vector<SweepRow>& rows);

}  // namespace fgc
