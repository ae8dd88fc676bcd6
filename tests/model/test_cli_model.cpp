// CLI of the model module (fgc leg-solve, fgc sag, fgc import-urdf): the JSON contract, agreement
// with the library, exit code 2 + flag name for bad arguments, 1 for runtime errors.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli_runner.h"
#include "fgc/model/leg_kinematics.h"
#include "fgc/model/robot_sag.h"
#include "fgc/util/units.h"
#include "test_helpers.h"

namespace fgc::model {
namespace {

struct CliRun {
  int code = -1;
  std::string out;  // stdout + stderr
};

CliRun Fgc(const std::string& args, bool merge_stderr = true) {
  const cli_test::CliResult c = cli_test::Run(args);
  return {c.code, merge_stderr ? c.all() : c.out};
}

nlohmann::json Json(const std::string& args) {
  CliRun r = Fgc(args, false);
  EXPECT_EQ(r.code, 0) << args << "\n" << r.out;
  return nlohmann::json::parse(r.out);
}

std::string TempFile(const std::string& name, const std::string& contents) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << contents;
  return path;
}

// Worked example of tests/model/test_leg_statics.cpp (docs/ef1-facts.md §5, reference script).
TEST(CliModel, LegSolveJsonContract) {
  nlohmann::json j =
      Json("leg-solve --leg RF --target 0.115,-0.090,-0.030 --force 0,0,-2.3608 --json");
  for (const char* key : {"q_cmd_rad", "q_actual_rad", "deflection_m", "foot_cmd_rigid_m",
                          "residual_m", "iterations", "converged"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_LT(j["residual_m"].get<double>(), 1e-10);
  EXPECT_GT(j["iterations"].get<int>(), 0);
  ASSERT_EQ(j["q_cmd_rad"].size(), 3u);
  ASSERT_EQ(j["q_actual_rad"].size(), 3u);
  ASSERT_EQ(j["deflection_m"].size(), 6u);
  const double q_cmd[3] = {0.27355121, 0.02038455, 0.13965862};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["q_cmd_rad"][i].get<double>(), q_cmd[i], 1e-8);
  // per link [wx, wz] = link1 [t1x, t1z] ...
  EXPECT_NEAR(j["deflection_m"][0].get<double>(), 3.54396734e-3, 1e-9);
  EXPECT_NEAR(j["deflection_m"][1].get<double>(), -5.16987794e-3, 1e-9);
  // Rigid FK at q_cmd in the BODY frame: shoulder (0.06045621, -0.0566555, -0.01526186)
  // plus the RF shoulder (0.055, -0.03, 0).
  EXPECT_NEAR(j["foot_cmd_rigid_m"][0].get<double>(), 0.11545621, 1e-8);
  EXPECT_NEAR(j["foot_cmd_rigid_m"][1].get<double>(), -0.0866555, 1e-7);
  EXPECT_NEAR(j["foot_cmd_rigid_m"][2].get<double>(), -0.01526186, 1e-8);
}

TEST(CliModel, LegSolveDefaultsAndText) {
  CliRun r = Fgc("leg-solve --leg LF --target 0.115,0.09,-0.03");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("converged"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("q_cmd_rad"), std::string::npos) << r.out;
  CliRun h = Fgc("leg-solve --help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--target"), std::string::npos);
  EXPECT_NE(h.out.find("(m, body frame)"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("(N, body axes"), std::string::npos) << h.out;
}

TEST(CliModel, SagJsonMatchesLibrary) {
  nlohmann::json j = Json("sag --nominal --stance RF,LH,RH --angle-deg 180 --json");
  for (const char* key :
       {"roll_deg", "pitch_deg", "yaw_deg", "com_offset_m", "foot_forces_N", "converged"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["converged"].get<bool>());
  ASSERT_EQ(j["com_offset_m"].size(), 3u);
  ASSERT_EQ(j["foot_forces_N"].size(), 3u);
  EXPECT_FALSE(j["foot_forces_N"].contains("LF"));

  RobotModel r = testing::LoadEf1();
  SagProblem p;
  for (const LegModel& leg : r.legs) p.q_cmd_rad.push_back(leg.q_nominal_rad);
  p.stance = {false, true, true, true};
  auto s = SolveSag(r, p);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(j["roll_deg"].get<double>(), s->rpy_rad.x() * util::kDegPerRad, 1e-9);
  EXPECT_NEAR(j["pitch_deg"].get<double>(), s->rpy_rad.y() * util::kDegPerRad, 1e-9);
  EXPECT_NEAR(j["yaw_deg"].get<double>(), s->rpy_rad.z() * util::kDegPerRad, 1e-9);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(j["com_offset_m"][a].get<double>(), s->com_offset_m[a], 1e-12);
    EXPECT_NEAR(j["foot_forces_N"]["RF"][a].get<double>(), s->foot_forces_N[1][a], 1e-12);
  }
  // The weight is carried: sum of the stance forces = -m g_body (ceiling: pulled, Fz < 0).
  double fz = 0;
  for (const char* leg : {"RF", "LH", "RH"}) fz += j["foot_forces_N"][leg][2].get<double>();
  EXPECT_LT(fz, -4.0);
}

TEST(CliModel, SagQCmdFileEqualsNominal) {
  const std::string csv = TempFile("fgc_test_qcmd.csv",
                                   "leg,q1_rad,q2_rad,q3_rad\nLF,0,0,0\nRF,0,0,0\nLH,0,0,0\n"
                                   "RH,0,0,0\n");
  nlohmann::json a = Json("sag --q-cmd " + csv + " --stance RF,LH,RH --json");
  nlohmann::json b = Json("sag --nominal --stance RF,LH,RH --json");
  EXPECT_DOUBLE_EQ(a["roll_deg"].get<double>(), b["roll_deg"].get<double>());
  EXPECT_DOUBLE_EQ(a["com_offset_m"][2].get<double>(), b["com_offset_m"][2].get<double>());
  // Default stance is every leg; floor (0 deg) pushes the feet up (Fz > 0).
  nlohmann::json f = Json("sag --q-cmd " + csv + " --angle-deg 0 --json");
  ASSERT_EQ(f["foot_forces_N"].size(), 4u);
  EXPECT_GT(f["foot_forces_N"]["LF"][2].get<double>(), 0.0);

  const std::string bad =
      TempFile("fgc_test_qcmd_bad.csv", "leg,q1_rad,q2_rad,q3_rad\nLF,0,0,0\nRF,0,x,0\n");
  CliRun r = Fgc("sag --q-cmd " + bad + " --json");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("fgc_test_qcmd_bad.csv:3"), std::string::npos) << r.out;
  const std::string missing =
      TempFile("fgc_test_qcmd_missing.csv", "leg,q1_rad,q2_rad,q3_rad\nLF,0,0,0\n");
  r = Fgc("sag --q-cmd " + missing);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("missing a row for leg RF"), std::string::npos) << r.out;
  std::filesystem::remove(csv);
  std::filesystem::remove(bad);
  std::filesystem::remove(missing);
}

TEST(CliModel, BadArgumentsExit2NamingTheFlag) {
  struct Case {
    const char* args;
    const char* flag;
  } cases[] = {
      {"leg-solve --leg RF --target 1,2", "--target"},
      {"leg-solve --leg RF --target 0.1,0.1,0 --force 1", "--force"},
      {"leg-solve --leg XX --target 0.1,0.1,0", "--leg"},
      {"leg-solve --leg RF --target 0.1,-0.1,0 --bending foo", "--bending"},
      {"sag --nominal --stance RF,XX", "--stance"},
      {"sag --nominal --angle-deg abc", "--angle-deg"},
      {"sag", "--nominal"},
      {"sag --nominal --q-cmd x.csv", "--q-cmd"},
      {"sag --nominal --no-such-flag", "--no-such-flag"},
  };
  for (const Case& c : cases) {
    CliRun r = Fgc(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.flag), std::string::npos) << c.args << "\n" << r.out;
  }
}

TEST(CliModel, RuntimeFailuresExit1) {
  CliRun r = Fgc("leg-solve --leg RF --target 0.3,0.3,0.3");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("unreachable"), std::string::npos) << r.out;
  r = Fgc("leg-solve --robot /nonexistent/robot.yaml --leg RF --target 0.1,0.1,0");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/robot.yaml"), std::string::npos) << r.out;
  r = Fgc("sag --nominal --stance LF");  // one point foot cannot hold the body
  EXPECT_EQ(r.code, 1) << r.out;
  const std::string bad_robot = TempFile(
      "fgc_test_bad_robot.yaml",
      testing::ReplaceNth(testing::ReadText(testing::Ef1Path()), "mass_kg: 0.487", "mass_kg: -1"));
  r = Fgc("sag --nominal --robot " + bad_robot);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("fgc_test_bad_robot.yaml:14: mass_kg: expected a positive number"),
            std::string::npos)
      << r.out;
  std::filesystem::remove(bad_robot);
}

// import-urdf end to end: the bundled EF-I URDF + side file -> a robot file that loads and has
// ef1.yaml's foot positions; the written file records its provenance.
TEST(CliModel, ImportUrdfWritesARobotFileWithEf1Kinematics) {
  cli_test::ScratchDir dir("import_urdf");
  const std::string data = FGC_TEST_DATA_DIR;
  const std::string out = (dir.path() / "ef1_from_urdf.yaml").string();
  const CliRun r = Fgc("import-urdf " + data + "/robots/ef1.urdf --stiffness " + data +
                       "/robots/ef1_urdf_side.yaml --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("EF-I: 4 legs (LF, RF, LH, RH), mass 0.487 kg"), std::string::npos) << r.out;
  const RobotModel imp = util::ValueOrThrow(LoadRobot(out));
  const RobotModel ref = testing::LoadEf1();
  const double q[3] = {0.3, -0.4, 0.5}, w[6] = {0.001, -0.002, 0.003, 0.0, -0.001, 0.002};
  for (int l = 0; l < 4; ++l)
    EXPECT_LT((BodyFootPosition<double>(imp.legs[l], imp.bending, q, w) -
               BodyFootPosition<double>(ref.legs[l], ref.bending, q, w))
                  .norm(),
              1e-9);
  const std::string text = testing::ReadText(out);
  EXPECT_NE(text.find("type: transform"), std::string::npos);
  EXPECT_NE(text.find("provenance:"), std::string::npos);
  EXPECT_NE(text.find("ef1_urdf_side.yaml"), std::string::npos);  // an input of the run

  nlohmann::json j = Json("import-urdf " + data + "/robots/ef1.urdf --stiffness " + data +
                          "/robots/ef1_urdf_side.yaml --out " + out + " --json");
  EXPECT_EQ(j["robot"], "EF-I");
  EXPECT_NEAR(j["mass_kg"].get<double>(), 0.487, 1e-12);
  EXPECT_EQ(j["legs"].size(), 4u);
  EXPECT_EQ(j["legs"][0]["joints"], 3);
}

TEST(CliModel, ImportUrdfBadInputsExitNonZeroNamingTheFileAndKey) {
  cli_test::ScratchDir dir("import_urdf_bad");
  const std::string data = FGC_TEST_DATA_DIR;
  const std::string urdf = data + "/robots/ef1.urdf";
  const std::string side_text = testing::ReadText(data + "/robots/ef1_urdf_side.yaml");
  const std::string out = (dir.path() / "out.yaml").string();
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string p = (dir.path() / name).string();
    std::ofstream(p) << text;
    return p;
  };
  auto expect_error = [&](const std::string& args, int code, const std::string& needle) {
    const CliRun r = Fgc("import-urdf " + args + " --out " + out);
    EXPECT_EQ(r.code, code) << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  };
  // Missing files.
  expect_error(
      dir.path().string() + "/nope.urdf --stiffness " + data + "/robots/ef1_urdf_side.yaml", 1,
      "nope.urdf: cannot open URDF file");
  expect_error(urdf + " --stiffness " + dir.path().string() + "/nope.yaml", 1,
               "nope.yaml: cannot open side file");
  // A bad side-file key and an unknown foot link.
  const std::string bad_key =
      write("bad_key.yaml", testing::ReplaceNth(side_text, "shoulder_link:", "shoulder_lnk:"));
  expect_error(urdf + " --stiffness " + bad_key, 1,
               "bad_key.yaml:18: legs[0].shoulder_lnk: unknown key");
  const std::string bad_foot = write(
      "bad_foot.yaml", testing::ReplaceNth(side_text, "foot_link: RF_foot", "foot_link: RF_toe"));
  expect_error(urdf + " --stiffness " + bad_foot, 1,
               "bad_foot.yaml:31: legs[1].foot_link: unknown link 'RF_toe' (");
  // Not a URDF.
  const std::string not_urdf = write("not.urdf", "<robot name='x'><joint name='j'/></robot>");
  expect_error(not_urdf + " --stiffness " + data + "/robots/ef1_urdf_side.yaml", 1,
               "not.urdf: not a valid URDF file");
  // Missing flags: usage errors.
  expect_error(urdf, 2, "--stiffness");
}

}  // namespace
}  // namespace fgc::model
