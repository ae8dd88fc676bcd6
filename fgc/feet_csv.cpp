#include "fgc/feet_csv.h"

#include <vector>

#include "fgc/compensator.h"
#include "model/util/csv.h"

namespace fgc {

util::Status FeetCsv::RequireRows(const StanceSet& stance, const model::RobotModel& robot) const {
  for (int i = 0; i < robot.num_legs(); ++i)
    if (stance.Has(i) && !given.Has(i))
      return util::InvalidArgument(source + ": no row for stance leg " + robot.legs[i].name);
  return util::Status::Ok();
}

util::Expected<FeetCsv> ReadFeetCsv(const std::string& path, const model::RobotModel& robot) {
  util::Expected<util::CsvTable> table = util::ReadCsv(path);
  if (!table.ok()) return table.status();
  const util::CsvTable& t = *table;
  FeetCsv feet;
  feet.source = path;
  feet.feet_m = ZeroLegVectors();
  const std::vector<Eigen::Vector3d> nominal = NominalFeet(robot);
  for (int i = 0; i < robot.num_legs(); ++i) feet.feet_m[i] = nominal[i];
  try {  // Require and Number throw util::Error naming the file (and line)
    const int cl = t.Require("leg"), cx = t.Require("x_m"), cy = t.Require("y_m"),
              cz = t.Require("z_m");
    for (std::size_t row = 0; row < t.rows.size(); ++row) {
      const std::string& name = t.rows[row][cl];
      const int i = robot.LegIndex(name);
      if (i < 0)
        return util::InvalidArgument(path + ":" + std::to_string(t.line_numbers[row]) +
                                     ": unknown leg '" + name + "' (robot has " + robot.LegNames() +
                                     ")");
      feet.feet_m[i] = Eigen::Vector3d(t.Number(row, cx), t.Number(row, cy), t.Number(row, cz));
      feet.given.Set(i);
    }
  } catch (const util::Error& e) {
    return util::InvalidArgument(e.what());
  }
  return feet;
}

}  // namespace fgc
