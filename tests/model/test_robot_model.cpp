// Robot file loading, validation errors, save/load round trip, gravity helper.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "fgc/model/leg_kinematics.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/units.h"
#include "test_helpers.h"

namespace fgc::model {
namespace {

using testing::Ef1Path;
using testing::LoadEf1;
using testing::ReadText;
using testing::ReplaceNth;

TEST(RobotModel, LoadsEf1) {
  RobotModel r = LoadEf1();
  EXPECT_EQ(r.name, "EF-I");
  EXPECT_DOUBLE_EQ(r.mass_kg, 0.487);
  EXPECT_DOUBLE_EQ(r.gravity_mps2, 9.8);
  EXPECT_EQ(r.bending, BendingModel::kPaperAtan);
  ASSERT_EQ(r.num_legs(), 4);
  EXPECT_EQ(r.LegNames(), "LF, RF, LH, RH");
  EXPECT_EQ(r.LegIndex("LH"), 2);
  EXPECT_EQ(r.LegIndex("XX"), -1);
  EXPECT_EQ(*r.RequireLeg("LH"), 2);
  EXPECT_EQ(r.RequireLeg("XX").status().message(), "unknown leg 'XX' (robot has LF, RF, LH, RH)");
  for (const LegModel& leg : r.legs) {
    EXPECT_EQ(leg.num_joints(), 3);
    EXPECT_EQ(leg.num_links(), 3);
    EXPECT_EQ(leg.num_deflections(), 6);
    EXPECT_TRUE(leg.closed_form_ik.valid);
    // docs/ef1-facts.md §3: link 1 z 401.8 x 218.6, link 2 z 516.2 x 302.7, link 3 z 973.5 x 881.4
    EXPECT_DOUBLE_EQ(leg.links[0].k_z_N_per_m, 401.8);
    EXPECT_DOUBLE_EQ(leg.links[0].k_x_N_per_m, 218.6);
    EXPECT_DOUBLE_EQ(leg.links[2].k_x_N_per_m, 881.4);
    EXPECT_DOUBLE_EQ(leg.joints[1].stiffness_Nm_per_rad, 3e4);
    EXPECT_DOUBLE_EQ(leg.ankle_stiffness_Nm_per_rad.x(), 0.001);
  }
  EXPECT_DOUBLE_EQ(r.legs[1].body_p_shoulder_m.y(), -0.03);
}

// Rigid FK of every leg against the facts' closed-form FK (independent derivation).
TEST(RobotModel, Ef1ChainMatchesFactsFk) {
  RobotModel r = LoadEf1();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const LegModel& leg : r.legs) {
    double q0[3] = {0, 0, 0};
    Eigen::Vector3d nominal = ShoulderFootPosition<double>(leg, r.bending, q0, nullptr);
    EXPECT_NEAR(std::abs(nominal.x()), 0.060, 1e-15);
    EXPECT_NEAR(std::abs(nominal.y()), 0.060, 1e-15);
    EXPECT_NEAR(nominal.z(), -0.030, 1e-15);
    Eigen::Vector3d body = BodyFootPosition<double>(leg, r.bending, q0, nullptr);
    EXPECT_NEAR(std::abs(body.x()), 0.115, 1e-15);
    EXPECT_NEAR(std::abs(body.y()), 0.090, 1e-15);
    for (int k = 0; k < 50; ++k) {
      double q[3] = {u(rng), u(rng), u(rng)};
      Eigen::Vector3d p = ShoulderFootPosition<double>(leg, r.bending, q, nullptr);
      EXPECT_LT((p - testing::FactsFk(leg.name, q)).norm(), 1e-15) << leg.name;
    }
  }
}

void ExpectSameRobot(const RobotModel& a, const RobotModel& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.mass_kg, b.mass_kg);
  EXPECT_EQ(a.gravity_mps2, b.gravity_mps2);
  EXPECT_EQ(a.body_p_com_m, b.body_p_com_m);
  EXPECT_EQ(a.body_size_m, b.body_size_m);
  EXPECT_EQ(a.bending, b.bending);
  ASSERT_EQ(a.num_legs(), b.num_legs());
  for (int i = 0; i < a.num_legs(); ++i) {
    const LegModel &x = a.legs[i], &y = b.legs[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.body_p_shoulder_m, y.body_p_shoulder_m);
    EXPECT_EQ(x.body_R_shoulder, y.body_R_shoulder);
    EXPECT_EQ(x.q_nominal_rad, y.q_nominal_rad);
    EXPECT_EQ(x.ankle_stiffness_Nm_per_rad, y.ankle_stiffness_Nm_per_rad);
    EXPECT_EQ(x.closed_form_ik.valid, y.closed_form_ik.valid);
    EXPECT_EQ(x.closed_form_ik.f0, y.closed_form_ik.f0);
    EXPECT_EQ(x.closed_form_ik.fz, y.closed_form_ik.fz);
    ASSERT_EQ(x.links.size(), y.links.size());
    for (std::size_t l = 0; l < x.links.size(); ++l) {
      EXPECT_EQ(x.links[l].name, y.links[l].name);
      EXPECT_EQ(x.links[l].length_m, y.links[l].length_m);
      EXPECT_EQ(x.links[l].k_x_N_per_m, y.links[l].k_x_N_per_m);
      EXPECT_EQ(x.links[l].k_z_N_per_m, y.links[l].k_z_N_per_m);
    }
    ASSERT_EQ(x.joints.size(), y.joints.size());
    for (std::size_t j = 0; j < x.joints.size(); ++j) {
      EXPECT_EQ(x.joints[j].name, y.joints[j].name);
      EXPECT_EQ(x.joints[j].stiffness_Nm_per_rad, y.joints[j].stiffness_Nm_per_rad);
      EXPECT_EQ(x.joints[j].lower_rad, y.joints[j].lower_rad);
      EXPECT_EQ(x.joints[j].upper_rad, y.joints[j].upper_rad);
    }
    ASSERT_EQ(x.chain.size(), y.chain.size());
    for (std::size_t c = 0; c < x.chain.size(); ++c) {
      EXPECT_EQ(x.chain[c].type, y.chain[c].type);
      EXPECT_EQ(x.chain[c].alpha_rad, y.chain[c].alpha_rad);
      EXPECT_EQ(x.chain[c].a_m, y.chain[c].a_m);
      EXPECT_EQ(x.chain[c].theta_rad, y.chain[c].theta_rad);
      EXPECT_EQ(x.chain[c].d_m, y.chain[c].d_m);
      EXPECT_EQ(x.chain[c].joint, y.chain[c].joint);
      EXPECT_EQ(x.chain[c].link, y.chain[c].link);
    }
  }
}

TEST(RobotModel, SaveLoadRoundTrip) {
  RobotModel r = LoadEf1();
  // Exercise the optional fields too.
  r.bending = BendingModel::kEulerBernoulli;
  r.body_p_com_m = Eigen::Vector3d(0.001, -0.002, 0.0031);
  r.legs[0].joints[0].stiffness_Nm_per_rad = std::numeric_limits<double>::infinity();
  r.legs[0].joints[1].lower_rad = -1.25;
  r.legs[0].joints[1].upper_rad = 0.1 + 0.2;  // not exactly representable in short form
  r.legs[2].body_R_shoulder = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::string text = RobotToYaml(r);
  auto back = ParseRobotYaml(text, "roundtrip.yaml");
  ASSERT_TRUE(back.ok()) << back.status().ToString() << "\n" << text;
  ExpectSameRobot(r, *back);
  EXPECT_EQ(RobotToYaml(*back), text);

  const std::string path =
      (std::filesystem::temp_directory_path() / "fgc_test_robot_roundtrip.yaml").string();
  ASSERT_TRUE(SaveRobot(r, path).ok());
  auto loaded = LoadRobot(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  ExpectSameRobot(r, *loaded);
  EXPECT_EQ(loaded->source_path, path);
  std::filesystem::remove(path);
}

// Loads a mutated copy of ef1.yaml and returns the error message ("" if it loads).
std::string ErrorOf(const std::string& text) {
  auto r = ParseRobotYaml(text, "ef1.yaml");
  if (r.ok()) return "";
  EXPECT_EQ(r.status().code(), util::StatusCode::kInvalidArgument);
  return r.status().message();
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE((haystack).find(needle), std::string::npos) << "message: " << (haystack)

TEST(RobotModel, ErrorsNameFileAndKeyPath) {
  const std::string base = ReadText(Ef1Path());
  ASSERT_EQ(ErrorOf(base), "");
  const std::string link1 = "{name: link1, length_m: 0.060,";

  std::string m = ErrorOf(ReplaceNth(base, link1, "{name: link1, length_m: -0.06,", 1));
  EXPECT_CONTAINS(m, "ef1.yaml:49: legs[1].links[0].length_m: expected a positive number");
  EXPECT_CONTAINS(m, "-0.06");

  m = ErrorOf(ReplaceNth(base, link1, "{name: link1, length_m: abc,", 3));
  EXPECT_CONTAINS(m, "ef1.yaml:97: legs[3].links[0].length_m:");
  EXPECT_CONTAINS(m, "'abc'");

  m = ErrorOf(ReplaceNth(base, "mass_kg: 0.487\n", ""));
  EXPECT_CONTAINS(m, "ef1.yaml:12: mass_kg: missing required key");

  m = ErrorOf(ReplaceNth(base, "k_z_N_per_m: 516.2", "k_z_N_per_m: 0", 2));
  EXPECT_CONTAINS(m, "legs[2].links[1].k_z_N_per_m: expected a positive number");

  m = ErrorOf(ReplaceNth(base, "k_z_N_per_m: 516.2", "k_zz_N_per_m: 516.2", 0));
  EXPECT_CONTAINS(m, "legs[0].links[1].k_zz_N_per_m: unknown key");

  m = ErrorOf(ReplaceNth(base, "{type: joint, joint: 2}", "{type: hinge, joint: 2}", 1));
  EXPECT_CONTAINS(m, "legs[1].chain[5].type: expected one of fixed, joint, transform, deflection");

  m = ErrorOf(ReplaceNth(base, "{type: joint, joint: 2}", "{type: joint, joint: 3}", 0));
  EXPECT_CONTAINS(m, "legs[0].chain[5].joint: expected an index into joints (0..2)");

  m = ErrorOf(ReplaceNth(base, "{type: joint, joint: 2}", "{type: joint, joint: 1}", 0));
  EXPECT_CONTAINS(m, "legs[0].chain[5].joint: joint 1 appears twice");

  m = ErrorOf(ReplaceNth(base, "{type: deflection, link: 2}", "{type: fixed}", 0));
  EXPECT_CONTAINS(m, "legs[0].chain: links[2] (link3) has no 'type: deflection' element");

  m = ErrorOf(ReplaceNth(base, "body_p_shoulder_m: [0.055, -0.03, 0.0]",
                         "body_p_shoulder_m: [0.055, -0.03]"));
  EXPECT_CONTAINS(m, "legs[1].body_p_shoulder_m: expected 3 numbers, got 2");

  m = ErrorOf(ReplaceNth(base, "bending_model: paper_atan", "bending_model: timoshenko"));
  EXPECT_CONTAINS(m, "bending_model: expected paper_atan or euler_bernoulli");

  // LF given RF's sign set: the closed form must be rejected, not silently wrong.
  m = ErrorOf(ReplaceNth(base, "closed_form_ik: [-1, 1, 1, 1, -1, 1]",
                         "closed_form_ik: [1, -1, 1, 1, 1, -1]"));
  EXPECT_CONTAINS(m, "legs[0].closed_form_ik: this sign set does not invert the leg's chain");
  // RF with the facts' C++-convention set (q1 mirrored) is rejected too.
  m = ErrorOf(ReplaceNth(base, "closed_form_ik: [1, -1, 1, 1, 1, -1]",
                         "closed_form_ik: [1, -1, -1, -1, 1, -1]"));
  EXPECT_CONTAINS(m, "legs[1].closed_form_ik: this sign set does not invert the leg's chain");

  m = ErrorOf(ReplaceNth(base, "closed_form_ik: [-1, 1, 1, 1, -1, 1]",
                         "closed_form_ik: [-1, 1, 1, 1, -1, 0.5]"));
  EXPECT_CONTAINS(m, "legs[0].closed_form_ik[5]: expected +1 or -1");

  m = ErrorOf(ReplaceNth(base, "  - name: RH", "  - name: LF"));
  EXPECT_CONTAINS(m, "legs[3].name: duplicate leg name 'LF'");

  m = ErrorOf(ReplaceNth(base, "format_version: 1", "format_version: 2"));
  EXPECT_CONTAINS(m, "format_version: unsupported version");

  m = ErrorOf(ReplaceNth(base, "q_nominal_rad: [0.0, 0.0, 0.0]", "q_nominal_rad: [0.0, 0.0]", 2));
  EXPECT_CONTAINS(m, "legs[2].q_nominal_rad: expected 3 numbers, got 2");

  m = ErrorOf("legs: [1, 2\n");
  EXPECT_CONTAINS(m, "ef1.yaml:");
  EXPECT_CONTAINS(m, "YAML syntax error");

  m = ErrorOf("");
  EXPECT_CONTAINS(m, "ef1.yaml: empty robot file");

  // Infinite stiffness is accepted (a rigid link / joint).
  EXPECT_EQ(ErrorOf(ReplaceNth(base, "k_x_N_per_m: 218.6", "k_x_N_per_m: .inf")), "");
}

TEST(RobotModel, NamesAreIdentifiers) {
  EXPECT_TRUE(model::IsValidName("EF-I"));
  EXPECT_TRUE(model::IsValidName("q_2"));
  EXPECT_TRUE(model::IsValidName(std::string(32, 'a')));
  EXPECT_FALSE(model::IsValidName(std::string(33, 'a')));
  EXPECT_FALSE(model::IsValidName(""));
  for (const char* bad : {"L F", "LF\"", "a,b", "*/", "a.b", "x\n", "\xc3\xa9"})
    EXPECT_FALSE(model::IsValidName(bad)) << bad;
}

TEST(RobotModel, MissingFile) {
  auto r = LoadRobot("/nonexistent/robot.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), util::StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("/nonexistent/robot.yaml"), std::string::npos);
}

TEST(RobotModel, GravityInBody) {
  Eigen::Vector3d floor = GravityInBody(0.0, 9.8);
  EXPECT_NEAR((floor - Eigen::Vector3d(0, 0, -9.8)).norm(), 0.0, 1e-12);
  Eigen::Vector3d wall = GravityInBody(util::kPi / 2, 9.8);  // x up the wall: gravity along -x
  EXPECT_NEAR((wall - Eigen::Vector3d(-9.8, 0, 0)).norm(), 0.0, 1e-12);
  Eigen::Vector3d ceiling = GravityInBody(util::kPi, 9.8);  // z points down, away from the ceiling
  EXPECT_NEAR((ceiling - Eigen::Vector3d(0, 0, 9.8)).norm(), 0.0, 1e-12);
}

TEST(RobotModel, BendingModelStrings) {
  BendingModel m;
  EXPECT_TRUE(FromString("euler_bernoulli", &m));
  EXPECT_EQ(m, BendingModel::kEulerBernoulli);
  EXPECT_STREQ(ToString(BendingModel::kPaperAtan), "paper_atan");
  EXPECT_FALSE(FromString("atan", &m));
}

}  // namespace
}  // namespace fgc::model
