// The analogue of the paper's Fig. comp(b) (declared in fgc/simulate.h); kept
// apart from SimulateGait so that it does not pull in the whole-robot sag.
#include <sstream>

#include "fgc/model/leg_kinematics.h"
#include "fgc/simulate.h"
#include "fgc/util/csv.h"
#include "fgc/util/options_check.h"

namespace fgc {

util::Status SweepOptions::Validate() const {
  util::OptionsCheck check;
  check.Nested("compensator", compensator.Validate())
      .That(!s_values.empty(), "s_values", "at least one QP weight s", "none");
  for (double s : s_values) check.Positive("s_values[]", s);
  return check.Finite("dm_min_m", dm_min_m, "m")
      .Finite("dm_max_m", dm_max_m, "m")
      .That(dm_min_m < dm_max_m, "dm_min_m, dm_max_m", "dm_min_m < dm_max_m",
            util::FormatNumber(dm_min_m) + " >= " + util::FormatNumber(dm_max_m))
      .AtLeast("num_points", num_points, 2)
      .That(!swing_leg.empty(), "swing_leg", "a leg name", "\"\"");
}

util::Expected<std::vector<SweepRow>> SweepCompensation(const model::RobotModel& robot,
                                                        const SweepOptions& options) {
  FGC_RETURN_IF_ERROR(options.Validate());
  const int swing = robot.LegIndex(options.swing_leg);
  if (swing < 0) return util::InvalidArgument("unknown swing leg '" + options.swing_leg + "'");
  const int n = robot.num_legs();
  std::vector<Eigen::Vector3d> nominal = NominalFeet(robot);
  StanceSet stance = StanceSet::All(n);
  stance.Set(swing, false);
  std::vector<SweepRow> rows;
  for (double s : options.s_values) {
    CompensatorOptions co = options.compensator;
    co.forces.SetScalarS(s);
    co.enabled = true;
    OnlineCompensator comp(robot, co);
    for (int p = 0; p < options.num_points; ++p) {
      const double dm =
          options.dm_min_m + (options.dm_max_m - options.dm_min_m) * p / (options.num_points - 1);
      LegVectors feet = ZeroLegVectors();
      for (int i = 0; i < n; ++i) feet[i] = nominal[i] - Eigen::Vector3d(dm, 0, 0);
      CompensatorSummary sum = comp.Update(stance, feet);
      if (!sum.converged)
        return util::Status(sum.status.code(), "s = " + std::to_string(s) +
                                                   ", D_m = " + std::to_string(dm) +
                                                   " m: " + sum.status.message());
      for (int i = 0; i < n; ++i) {
        if (!stance.Has(i)) continue;
        const LegCommand& c = comp.command(i);
        const Eigen::Vector3d cmd = model::BodyFootPosition<double>(robot.legs[i], robot.bending,
                                                                    c.q_cmd_rad.data(), nullptr);
        rows.push_back({s, dm, robot.legs[i].name, cmd.z() - feet[i].z(), c.force_N.z()});
      }
    }
  }
  return rows;
}

std::string SweepCsv(const std::vector<SweepRow>& rows) {
  std::ostringstream os;
  os << "s,D_m_mm,leg,dz_mm,fz_N\n";
  for (const SweepRow& r : rows) {
    os << util::FormatDouble(r.s) << "," << util::FormatDouble(r.dm_m * 1e3) << ","
       << util::CsvField(r.leg) << "," << util::FormatDouble(r.dz_m * 1e3) << ","
       << util::FormatDouble(r.fz_N) << "\n";
  }
  return os.str();
}

}  // namespace fgc
