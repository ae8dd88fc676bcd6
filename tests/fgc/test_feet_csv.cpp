// fgc::ReadFeetCsv (the --feet file of `fgc distribute`): positions by leg name, nominal feet
// for legs without a row, and errors naming file:line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fgc/compensator.h"
#include "fgc/feet_csv.h"
#include "fgc/model/robot_model.h"

namespace fgc {
namespace {

namespace fs = std::filesystem;

model::RobotModel Robot() {
  return util::ValueOrThrow(model::LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml"));
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "fgc_test_feet_csv";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(FeetCsv, ReadsRowsByLegNameAndKeepsTheNominalFeetOfTheOthers) {
  const model::RobotModel r = Robot();
  const std::string path =
      WriteFile("good.csv", "leg,x_m,y_m,z_m\nLH,-0.1,0.1,0.02\nRF,0.1,-0.1,0\n");
  const util::Expected<FeetCsv> feet = ReadFeetCsv(path, r);
  ASSERT_TRUE(feet.ok()) << feet.status().message();
  EXPECT_EQ(feet->source, path);
  const int rf = r.LegIndex("RF"), lh = r.LegIndex("LH");
  ASSERT_GE(rf, 0);
  ASSERT_GE(lh, 0);
  EXPECT_EQ(feet->feet_m[rf], Eigen::Vector3d(0.1, -0.1, 0.0));
  EXPECT_EQ(feet->feet_m[lh], Eigen::Vector3d(-0.1, 0.1, 0.02));
  const std::vector<Eigen::Vector3d> nominal = NominalFeet(r);
  for (int i = 0; i < r.num_legs(); ++i) {
    EXPECT_EQ(feet->given.Has(i), i == rf || i == lh) << r.legs[i].name;
    if (i != rf && i != lh) {
      EXPECT_EQ(feet->feet_m[i], nominal[i]) << r.legs[i].name;
    }
  }
  StanceSet stance;
  stance.Set(rf);
  stance.Set(lh);
  EXPECT_TRUE(feet->RequireRows(stance, r).ok());
  stance.Set(r.LegIndex("RH"));
  const util::Status missing = feet->RequireRows(stance, r);
  EXPECT_EQ(missing.code(), util::StatusCode::kInvalidArgument);
  EXPECT_EQ(missing.message(), path + ": no row for stance leg RH");
}

TEST(FeetCsv, BadRowsNameFileAndLine) {
  const model::RobotModel r = Robot();
  const std::string bad_number =
      WriteFile("bad_number.csv", "leg,x_m,y_m,z_m\nRF,0.1,-0.1,0\nLH,abc,0.1,0\n");
  util::Expected<FeetCsv> feet = ReadFeetCsv(bad_number, r);
  ASSERT_FALSE(feet.ok());
  EXPECT_EQ(feet.status().code(), util::StatusCode::kInvalidArgument);
  const std::string m = feet.status().message();
  EXPECT_NE(m.find(bad_number + ":3"), std::string::npos) << m;
  EXPECT_NE(m.find("column 'x_m'"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a number, got 'abc'"), std::string::npos) << m;

  const std::string unknown = WriteFile("unknown.csv", "leg,x_m,y_m,z_m\nXX,0,0,0\n");
  feet = ReadFeetCsv(unknown, r);
  ASSERT_FALSE(feet.ok());
  EXPECT_EQ(feet.status().message(),
            unknown + ":2: unknown leg 'XX' (robot has " + r.LegNames() + ")");

  const std::string no_column = WriteFile("no_column.csv", "leg,x_m,y_m\nRF,0,0\n");
  feet = ReadFeetCsv(no_column, r);
  ASSERT_FALSE(feet.ok());
  EXPECT_NE(feet.status().message().find("missing column 'z_m'"), std::string::npos)
      << feet.status().message();

  feet = ReadFeetCsv(WriteFile("x", "") + "_does_not_exist.csv", r);
  EXPECT_FALSE(feet.ok());
}

}  // namespace
}  // namespace fgc
