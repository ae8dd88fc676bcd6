#include "fgc/simulate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fgc/model/leg_ik.h"
#include "fgc/model/robot_sag.h"
#include "fgc/util/csv.h"
#include "fgc/util/options_check.h"
#include "fgc/util/progress.h"
#include "fgc/util/units.h"

namespace fgc {

namespace {}

std::string SimulationResult::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  os << "peak-to-peak roll " << roll_p2p_rad[0] * util::kDegPerRad << " -> "
     << roll_p2p_rad[1] * util::kDegPerRad << " deg, pitch " << pitch_p2p_rad[0] * util::kDegPerRad
     << " -> " << pitch_p2p_rad[1] * util::kDegPerRad << " deg, CoM height " << com_z_p2p_m[0] * 1e3
     << " -> " << com_z_p2p_m[1] * 1e3 << " mm (No FGC -> FGC)";
  return os.str();
}

std::string SimulationResult::Csv() const {
  std::ostringstream os;
  os << "t_s,phase,stance,roll_nofgc_deg,pitch_nofgc_deg,com_dz_nofgc_mm,roll_fgc_deg,"
        "pitch_fgc_deg,com_dz_fgc_mm\n";
  for (const SimulationRow& r : rows) {
    os << util::FormatDouble(r.t_s) << "," << r.phase << ","
       << util::CsvField(r.stance, /*always_quote=*/true);
    for (int k = 0; k < 2; ++k) {
      os << "," << util::FormatDouble(r.rpy_rad[k](0) * util::kDegPerRad) << ","
         << util::FormatDouble(r.rpy_rad[k](1) * util::kDegPerRad) << ","
         << util::FormatDouble(r.com_offset_m[k](2) * 1e3);
    }
    os << "\n";
  }
  return os.str();
}

util::Status SimulationOptions::Validate() const {
  return util::OptionsCheck().Nested("table", table.Validate()).Positive("tick_s", tick_s, "s");
}

util::Expected<SimulationResult> SimulateGait(const model::RobotModel& robot, const Gait& gait,
                                              const SimulationOptions& options) {
  FGC_RETURN_IF_ERROR(options.Validate());
  const int kinds = options.fgc_enabled ? 2 : 1;  // [0] No FGC, [1] FGC
  CompensationTable tables[2];
  for (int k = 0; k < kinds; ++k) {
    CompensationTableOptions to = options.table;
    to.online = false;
    to.compensator.enabled = k == 1;
    auto t = BuildCompensationTable(robot, gait, to);
    FGC_RETURN_IF_ERROR(t);
    tables[k] = std::move(t).value();
  }
  model::SagOptions sag;
  sag.climbing_angle_rad = options.table.compensator.forces.climbing_angle_rad;
  const int n = robot.num_legs();
  const int ticks = static_cast<int>(std::lround(gait.period_s() / options.tick_s));
  SimulationResult res;
  std::vector<Eigen::VectorXd> q_ik(n);
  for (int i = 0; i < n; ++i) q_ik[i] = Eigen::VectorXd::Zero(robot.legs[i].num_joints());
  util::Progress progress("simulate", ticks, "ticks");
  if (!options.progress) progress.set_enabled(false);
  for (int tick = 0; tick < ticks; ++tick) {
    const double t = tick * options.tick_s;
    SimulationRow row;
    row.t_s = t;
    row.phase = gait.PhaseIndex(t);
    const StanceSet stance = gait.Stance(t);
    row.stance = stance.ToString(gait.leg_names());
    model::SagProblem prob;
    prob.stance.resize(n);
    prob.nominal_body_p_anchor_m.resize(n);
    std::vector<Eigen::VectorXd> q_rigid(n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d foot = gait.Foot(i, t);
      util::Status st =
          model::SolveRigidIk(robot.legs[i], foot, options.table.compensator.ik, &q_ik[i]);
      if (!st.ok())
        return util::Status(st.code(), "t = " + std::to_string(t) + " s, leg " +
                                           robot.legs[i].name + ": " + st.message());
      q_rigid[i] = q_ik[i];
      prob.stance[i] = stance.Has(i);
      prob.nominal_body_p_anchor_m[i] = foot;
    }
    for (int k = 0; k < kinds; ++k) {
      const TableSample& s = tables[k].samples[tables[k].SampleAt(t)];
      prob.q_cmd_rad = q_rigid;
      for (int i = 0; i < n; ++i) {
        if (stance.Has(i)) prob.q_cmd_rad[i] += s.legs[i].dq_rad;
      }
      auto r = model::SolveSag(robot, prob, sag);
      if (!r.ok())
        return util::Status(r.status().code(),
                            "sag at t = " + std::to_string(t) + " s: " + r.status().message());
      row.rpy_rad[k] = r->rpy_rad;
      row.com_offset_m[k] = r->com_offset_m;
    }
    if (!options.fgc_enabled) {
      row.rpy_rad[1] = row.rpy_rad[0];
      row.com_offset_m[1] = row.com_offset_m[0];
    }
    res.rows.push_back(row);
    progress.Update(tick + 1);
  }
  progress.Finish();
  for (int k = 0; k < 2; ++k) {
    double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
    for (const SimulationRow& r : res.rows) {
      const double v[3] = {r.rpy_rad[k](0), r.rpy_rad[k](1), r.com_offset_m[k](2)};
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
    }
    res.roll_p2p_rad[k] = hi[0] - lo[0];
    res.pitch_p2p_rad[k] = hi[1] - lo[1];
    res.com_z_p2p_m[k] = hi[2] - lo[2];
  }
  return res;
}

nlohmann::json ToJson(const SimulationResult& result) {
  nlohmann::json j;
  const char* keys[2] = {"no_fgc", "fgc"};
  for (int k = 0; k < 2; ++k)
    j[keys[k]] = {{"roll_p2p_deg", result.roll_p2p_rad[k] * util::kDegPerRad},
                  {"pitch_p2p_deg", result.pitch_p2p_rad[k] * util::kDegPerRad},
                  {"com_z_p2p_mm", result.com_z_p2p_m[k] * 1e3}};
  return j;
}

}  // namespace fgc
