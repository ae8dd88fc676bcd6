#include "fgc/model/sag_csv.h"

#include <cmath>

#include "fgc/model/leg_kinematics.h"
#include "fgc/util/csv.h"

namespace fgc::model {

util::Expected<std::vector<Eigen::VectorXd>> ReadQCmdCsv(const RobotModel& r,
                                                         const std::string& path) {
  FGC_ASSIGN_OR_RETURN(const util::CsvTable t, util::ReadCsv(path));
  FGC_ASSIGN_OR_RETURN(const int cl, t.Require("leg"));
  std::vector<Eigen::VectorXd> q(r.num_legs());
  std::vector<int> line(r.num_legs(), 0);
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    const std::string& name = t.rows[row][cl];
    const int i = r.LegIndex(name);
    const std::string where = path + ":" + std::to_string(t.line_numbers[row]);
    if (i < 0)
      return util::InvalidArgument(where + ": unknown leg '" + name + "' (robot has " +
                                   r.LegNames() + ")");
    if (line[i])
      return util::InvalidArgument(where + ": leg " + name + " given twice (also line " +
                                   std::to_string(line[i]) + ")");
    line[i] = t.line_numbers[row];
    const int m = r.legs[i].num_joints();
    q[i].resize(m);
    // Column by column, each checked before the next is looked up: a leg with fewer joints
    // needs fewer columns, and the first problem of the row is the one reported.
    for (int j = 0; j < m; ++j) {
      FGC_ASSIGN_OR_RETURN(const int c, t.Require("q" + std::to_string(j + 1) + "_rad"));
      FGC_ASSIGN_OR_RETURN(q[i][j], t.Number(row, c));
      if (!std::isfinite(q[i][j]))
        return util::InvalidArgument(where + ": column 'q" + std::to_string(j + 1) +
                                     "_rad': expected a finite angle (rad)");
    }
  }
  for (int i = 0; i < r.num_legs(); ++i)
    if (!line[i]) return util::InvalidArgument(path + ": missing a row for leg " + r.legs[i].name);
  return q;
}

util::Expected<std::vector<Eigen::Vector3d>> ReadAnchorsCsv(
    const RobotModel& r, const std::string& path, const std::vector<bool>& stance,
    const std::vector<Eigen::VectorXd>& q_cmd_rad) {
  FGC_ASSIGN_OR_RETURN(const util::CsvTable t, util::ReadCsv(path));
  FGC_ASSIGN_OR_RETURN(const std::vector<int> col, t.RequireColumns({"leg", "x_m", "y_m", "z_m"}));
  std::vector<Eigen::Vector3d> a(r.num_legs());
  std::vector<bool> given(r.num_legs(), false);
  for (int i = 0; i < r.num_legs(); ++i)  // swing legs: rigid FK (unused)
    a[i] = BodyFootPosition<double>(r.legs[i], r.bending, q_cmd_rad[i].data(), nullptr);
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    const std::string& name = t.rows[row][col[0]];
    const int i = r.LegIndex(name);
    const std::string where = path + ":" + std::to_string(t.line_numbers[row]);
    if (i < 0) return util::InvalidArgument(where + ": unknown leg '" + name + "'");
    if (given[i]) return util::InvalidArgument(where + ": leg " + name + " given twice");
    given[i] = true;
    // z, y, then x: the order these cells have always been checked in (the CLI's
    // Vector3d(x, y, z) evaluated its arguments right to left), so a row with several bad
    // cells keeps naming the same one.
    for (int k = 2; k >= 0; --k) {
      FGC_ASSIGN_OR_RETURN(a[i][k], t.Number(row, col[k + 1]));
    }
  }
  for (int i = 0; i < r.num_legs(); ++i)
    if (stance[i] && !given[i])
      return util::InvalidArgument(path + ": missing an anchor for stance leg " + r.legs[i].name);
  return a;
}

}  // namespace fgc::model
