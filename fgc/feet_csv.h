#pragma once
// Feet CSVs: where the feet stand for a force distribution (`fgc distribute --feet`).
// Header leg,x_m,y_m,z_m; one row per leg (robot leg names), body frame, m. Legs without a
// row keep the robot's nominal foot (rigid FK at q_nominal).

#include <string>

#include "fgc/model/robot_model.h"
#include "fgc/stance.h"
#include "fgc/util/status.h"

namespace fgc {

struct FeetCsv {
  std::string source;  // file name (for messages)
  LegVectors feet_m;   // the row's position, else the nominal foot (m, body frame)
  StanceSet given;     // legs with a row (a later row of the same leg replaces an earlier one)

  // InvalidArgument "file: no row for stance leg RF" for the first stance leg without a row.
  util::Status RequireRows(const StanceSet& stance, const model::RobotModel& robot) const;
};

// Errors name the file and line: a missing column ("file: missing column 'x_m' (found: ...)"),
// a bad number ("file:3: column 'x_m': expected a number, got 'abc'"), an unknown leg
// ("file:3: unknown leg 'XX' (robot has RF, LF, ...)"), and util::ReadCsv's file checks.
util::Expected<FeetCsv> ReadFeetCsv(const std::string& path, const model::RobotModel& robot);

}  // namespace fgc
