#include "fgc/feet_csv.h"

#include <vector>

#include "fgc/compensator.h"
#include "fgc/util/csv.h"

namespace fgc {

util::Status FeetCsv::RequireRows(const StanceSet& stance, const model::RobotModel& robot) const {
  for (int i = 0; i < robot.num_legs(); ++i)
    if (stance.Has(i) && !given.Has(i))
      return util::InvalidArgument(source + ": no row for stance leg " + robot.legs[i].name);
  return util::Status::Ok();
}

util::Expected<FeetCsv> ReadFeetCsv(const std::string& path, const model::RobotModel& robot) {
  FGC_ASSIGN_OR_RETURN(const util::CsvTable t, util::ReadCsv(path));
  FeetCsv feet;
  feet.source = path;
  feet.feet_m = ZeroLegVectors();
  const std::vector<Eigen::Vector3d> nominal = NominalFeet(robot);
  for (int i = 0; i < robot.num_legs(); ++i) feet.feet_m[i] = nominal[i];
  FGC_ASSIGN_OR_RETURN(const std::vector<int> col, t.RequireColumns({"leg", "x_m", "y_m", "z_m"}));
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    const std::string& name = t.rows[row][col[0]];
    const int i = robot.LegIndex(name);
    if (i < 0)
      return util::InvalidArgument(path + ":" + std::to_string(t.line_numbers[row]) +
                                   ": unknown leg '" + name + "' (robot has " + robot.LegNames() +
                                   ")");
    for (int a = 0; a < 3; ++a) {
      FGC_ASSIGN_OR_RETURN(feet.feet_m[i][a], t.Number(row, col[a + 1]));
    }
    feet.given.Set(i);
  }
  return feet;
}

}  // namespace fgc
