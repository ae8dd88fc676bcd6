// Experiment file: parsing, validation messages (file:line: key), round trip.
#include <gtest/gtest.h>

#include "calib_test_helpers.h"
#include "fgc/calib/experiment.h"
#include "fgc/util/units.h"

namespace fgc::calib {
namespace {

const char* kGood = R"(format_version: 1
name: bench
gravity_mps2: 9.8
default_sigma_mm: 0.04
tags: {foot_tag_size_mm: 12, foot_tag_id: 10, body_tag_ids: [0, 1], body_R_group_rpy_deg: [0, 0, 90]}
priors:
  weight: 0.5
  links:
    - {link: link1, E_GPa: 2.3, extent_x_mm: 6, extent_z_mm: 4, wall_mm: 1}
cases:
  - name: a
    leg: LF
    q_cmd_deg: [0, 10, -20]
    load: {mass_kg: 0.1, direction_body: [0, 0, -2]}
    measured: {displacement_mm: [0.5, -1.0, 2.0], sigma_mm: [0.01, 0.02, 0.03]}
  - name: b
    leg: RF
    foot_target_mm: [115, -90, -30]
    load: {force_N: [0.2, 0, 0]}
    video: {tracks: t.csv, unloaded_frames: [0, 5], loaded_frames: [7, 12]}
)";

TEST(Experiment, ParsesAllForms) {
  util::Expected<Experiment> e = ParseExperimentYaml(kGood, "good.yaml", "/base");
  ASSERT_TRUE(e.ok()) << e.status().message();
  ASSERT_EQ(e->cases.size(), 2u);
  const BenchCase& a = e->cases[0];
  // Hung mass: F = m g along the unit direction: 0.1 * 9.8 = 0.98 N down.
  EXPECT_NEAR(a.force_N.z(), -0.98, 1e-12);
  EXPECT_NEAR(a.force_N.head<2>().norm(), 0.0, 1e-15);
  EXPECT_NEAR(a.q_cmd_rad[1], 10.0 * util::kRadPerDeg, 1e-15);
  EXPECT_NEAR(a.measured_displacement_m.z(), 2.0e-3, 1e-15);
  EXPECT_NEAR(a.measurement_cov_m2(2, 2), 9e-10, 1e-22);  // (0.03 mm)^2
  EXPECT_TRUE(e->cases[1].body_p_foot_target_m.has_value());
  EXPECT_EQ(e->cases[1].video->tracks_path, "/base/t.csv");
  EXPECT_EQ(e->cases[1].video->loaded.count(), 6);
  // Hollow section I_z = (b h^3 - b_i h_i^3)/12 with b = 6, h = 4, wall 1 (mm):
  // (6*64 - 4*8)/12 = 29.333 mm^4.
  ASSERT_EQ(e->priors.size(), 1u);
  EXPECT_NEAR(e->priors[0].I_z_m4(), 29.3333333333e-12, 1e-20);
  // I_x: (4*216 - 2*64)/12 = 61.333 mm^4.
  EXPECT_NEAR(e->priors[0].I_x_m4(), 61.3333333333e-12, 1e-20);
  EXPECT_DOUBLE_EQ(e->prior_weight, 0.5);
  // body_R_group: yaw 90 deg maps x to y.
  EXPECT_NEAR((e->tags->body_R_group * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(),
              0, 1e-12);
}

TEST(Experiment, ResolvesFootTargetsAndLegs) {
  model::RobotModel robot = testing::Ef1();
  Experiment e = util::ValueOrThrow(ParseExperimentYaml(kGood, "good.yaml"));
  ASSERT_TRUE(ResolveExperiment(robot, &e).ok());
  EXPECT_EQ(e.cases[1].leg_index, robot.LegIndex("RF"));
  // (115, -90, -30) mm is the RF nominal foot: all joints at 0 (docs/ef1-facts.md §1).
  EXPECT_NEAR(e.cases[1].q_cmd_rad.norm(), 0.0, 1e-9);
}

struct BadCase {
  const char* what;
  std::string yaml;
  std::string expect;  // substring of the message
};

TEST(Experiment, ErrorsNameFileLineAndKey) {
  const std::string head = "format_version: 1\ncases:\n  - name: a\n    leg: LF\n";
  std::vector<BadCase> bad = {
      {"no load", head + "    q_cmd_rad: [0, 0, 0]\n", "bad.yaml:3: cases[0].load: missing"},
      {"two configs",
       head +
           "    q_cmd_rad: [0, 0, 0]\n    q_cmd_deg: [0, 0, 0]\n    load: {force_N: [0, 0, 1]}\n",
       "exactly one of q_cmd_rad"},
      {"bad number", head + "    q_cmd_rad: [0, x, 0]\n    load: {force_N: [0, 0, 1]}\n",
       "bad.yaml:5: cases[0].q_cmd_rad[1]"},
      {"bad force", head + "    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 1]}\n",
       "cases[0].load.force_N: expected 3 numbers"},
      {"bad sigma",
       head + "    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 0, 1]}\n    measured: "
              "{displacement_mm: [1, 2, 3], sigma_mm: [0, 1, 1]}\n",
       "sigma_mm: expected 3 sigmas > 0"},
      {"bad frames",
       head + "    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 0, 1]}\n    video: {tracks: "
              "t.csv, unloaded_frames: [5, 2], loaded_frames: [6, 9]}\n",
       "unloaded_frames: expected [first, last]"},
      // Found by fuzzing: ids and frames beyond int used to overflow a cast (UBSan).
      {"huge frames",
       head + "    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 0, 1]}\n    video: {tracks: "
              "t.csv, unloaded_frames: [0, 1e20], loaded_frames: [6, 9]}\n",
       "bad.yaml:7: cases[0].video.unloaded_frames: expected [first, last] frame indices with 0 "
       "<= first <= last <= 2147483647"},
      {"huge tag id",
       "format_version: 1\ntags: {foot_tag_size_mm: 10, foot_tag_id: 1e30, body_tag_ids: [1]}\n" +
           head.substr(18) + "    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 0, 1]}\n",
       "bad.yaml:2: tags.foot_tag_id: expected an integer id"},
      {"fractional body tag id",
       "format_version: 1\ntags: {foot_tag_size_mm: 10, foot_tag_id: 1, body_tag_ids: [1, 2.5]}\n" +
           head.substr(18) + "    q_cmd_rad: [0, 0, 0]\n    load: {force_N: [0, 0, 1]}\n",
       "bad.yaml:2: tags.body_tag_ids[1]: expected an integer id"},
      {"version", "format_version: 2\ncases: []\n", "format_version: expected 1"},
      {"no cases", "format_version: 1\n", "cases: expected a non-empty list"},
      {"not yaml", "format_version: [1\n", "YAML syntax error"},
  };
  for (const BadCase& b : bad) {
    util::Expected<Experiment> e = ParseExperimentYaml(b.yaml, "bad.yaml");
    ASSERT_FALSE(e.ok()) << b.what;
    EXPECT_NE(e.status().message().find(b.expect), std::string::npos)
        << b.what << ": " << e.status().message();
  }
  // Resolution errors name the case and what was expected.
  model::RobotModel robot = testing::Ef1();
  Experiment e = util::ValueOrThrow(ParseExperimentYaml(
      head + "    q_cmd_rad: [0, 0]\n    load: {force_N: [0, 0, 1]}\n", "bad.yaml"));
  util::Status s = ResolveExperiment(robot, &e);
  EXPECT_NE(s.message().find("expected 3 joint angles"), std::string::npos) << s.message();
  Experiment e2 =
      util::ValueOrThrow(ParseExperimentYaml("format_version: 1\ncases:\n  - {leg: XX, q_cmd_rad: "
                                             "[0, 0, 0], load: {force_N: [0, 0, 1]}}\n",
                                             "bad.yaml"));
  s = ResolveExperiment(robot, &e2);
  EXPECT_NE(s.message().find("unknown leg 'XX'"), std::string::npos) << s.message();
}

TEST(Experiment, RoundTripsThroughYaml) {
  Experiment a = util::ValueOrThrow(ParseExperimentYaml(kGood, "good.yaml", "/base"));
  Experiment b =
      util::ValueOrThrow(ParseExperimentYaml(ExperimentToYaml(a, "/base"), "rt.yaml", "/base"));
  ASSERT_EQ(a.cases.size(), b.cases.size());
  for (std::size_t i = 0; i < a.cases.size(); ++i) {
    EXPECT_NEAR((a.cases[i].force_N - b.cases[i].force_N).norm(), 0, 1e-12);
    EXPECT_NEAR((a.cases[i].measured_displacement_m - b.cases[i].measured_displacement_m).norm(), 0,
                1e-12);
    EXPECT_NEAR((a.cases[i].measurement_cov_m2 - b.cases[i].measurement_cov_m2).norm(), 0, 1e-18);
    EXPECT_EQ(a.cases[i].video.has_value(), b.cases[i].video.has_value());
  }
  EXPECT_NEAR((a.tags->body_R_group - b.tags->body_R_group).norm(), 0, 1e-9);
  EXPECT_EQ(b.cases[1].video->tracks_path, "/base/t.csv");
  EXPECT_NEAR(b.priors[0].I_x_m4(), a.priors[0].I_x_m4(), 1e-24);
}

// Foot rotation rows and static-bias parts: parsed in their units, written back
// unchanged, and the inconsistent forms rejected with file:line and the key.
TEST(Experiment, RotationAndStaticBiasParts) {
  const std::string head =
      "format_version: 1\ncases:\n  - name: r\n    leg: LF\n    q_cmd_rad: [0, 0, 0]\n"
      "    load: {force_N: [0, 0, 1]}\n";
  const std::string good =
      head +
      "    measured: {displacement_mm: [1, 2, 3], cov_mm2: [4, 0, 0, 0, 4, 0, 0, 0, 4], "
      "cov_static_mm2: [1, 0, 0, 0, 1, 0, 0, 0, 1], rotation_deg: [0.5, -0.25, 2], "
      "cov_deg2: [0.01, 0, 0, 0, 0.04, 0, 0, 0, 0.09], cov_static_deg2: [0.005, 0, 0, 0, 0, 0, 0, "
      "0, 0]}\n";
  Experiment a = util::ValueOrThrow(ParseExperimentYaml(good, "rot.yaml"));
  const BenchCase& c = a.cases[0];
  const double rad = util::kRadPerDeg;
  EXPECT_TRUE(c.has_rotation);
  EXPECT_NEAR(c.measured_rotation_rad.z(), 2 * rad, 1e-15);
  EXPECT_NEAR(c.rotation_cov_rad2(1, 1), 0.04 * rad * rad, 1e-18);  // (0.2 deg)^2
  EXPECT_NEAR(c.rotation_static_cov_rad2(0, 0), 0.005 * rad * rad, 1e-18);
  EXPECT_NEAR(c.measurement_static_cov_m2(2, 2), 1e-6, 1e-18);  // 1 mm^2
  Experiment b = util::ValueOrThrow(ParseExperimentYaml(ExperimentToYaml(a), "rt.yaml"));
  const BenchCase& d = b.cases[0];
  EXPECT_TRUE(d.has_rotation);
  EXPECT_NEAR((d.measured_rotation_rad - c.measured_rotation_rad).norm(), 0, 1e-12);
  EXPECT_NEAR((d.rotation_cov_rad2 - c.rotation_cov_rad2).norm(), 0, 1e-15);
  EXPECT_NEAR((d.rotation_static_cov_rad2 - c.rotation_static_cov_rad2).norm(), 0, 1e-15);
  EXPECT_NEAR((d.measurement_static_cov_m2 - c.measurement_static_cov_m2).norm(), 0, 1e-15);
  struct Bad {
    std::string measured, needle;
  };
  for (const Bad& bad : std::vector<Bad>{
           {"{displacement_mm: [1, 2, 3], sigma_deg: [1, 1, 1]}", "without rotation_deg"},
           {"{displacement_mm: [1, 2, 3], rotation_deg: [100, 0, 0]}", "under 90 deg"},
           {"{displacement_mm: [1, 2, 3], rotation_deg: [1, 0, 0], sigma_deg: [1, 0, 1]}",
            "sigma_deg"},
           {"{displacement_mm: [1, 2, 3], cov_mm2: [1, 0, 0, 0, 1, 0, 0, 0, 1], cov_static_mm2: "
            "[2, "
            "0, 0, 0, 1, 0, 0, 0, 1]}",
            "cov_static_mm2"},
           {"{displacement_mm: [1, 2, 3], cov_static_mm2: [1, 0, 0, 0, 1, 0, 0, 0, 1]}",
            "needs cov_mm2"}}) {
    util::Expected<Experiment> e =
        ParseExperimentYaml(head + "    measured: " + bad.measured + "\n", "bad.yaml");
    ASSERT_FALSE(e.ok()) << bad.measured;
    EXPECT_NE(e.status().message().find("bad.yaml:"), std::string::npos) << e.status().message();
    EXPECT_NE(e.status().message().find(bad.needle), std::string::npos) << e.status().message();
  }
}

}  // namespace
}  // namespace fgc::calib
