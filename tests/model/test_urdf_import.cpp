// URDF import (model/urdf_import.h) and the chain elements it needs (transform, joint about an
// axis): the bundled EF-I URDF imports to ef1.yaml's kinematics and FGC table, the new elements'
// Jacobians and Hessian against central differences and Jets, side-file and URDF errors.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "fgc/compensation_table.h"
#include "fgc/compensator.h"
#include "fgc/gait.h"
#include "fgc/model/leg_kinematics.h"
#include "fgc/model/urdf_import.h"
#include "fgc/util/units.h"
#include "test_helpers.h"

namespace fgc::model {
namespace {

using testing::LoadEf1;
using testing::ReadText;
using testing::ReplaceNth;

std::string DataPath(const std::string& f) { return std::string(FGC_TEST_DATA_DIR) + "/" + f; }

RobotModel ImportEf1() {
  auto r = ImportUrdf(DataPath("robots/ef1.urdf"), DataPath("robots/ef1_urdf_side.yaml"));
  if (!r.ok()) throw std::runtime_error(r.status().ToString());
  return std::move(r).value();
}

std::string ImportError(const std::string& urdf, const std::string& side) {
  auto r = ImportUrdfText(urdf, "robot.urdf", side, "side.yaml");
  EXPECT_FALSE(r.ok());
  return r.ok() ? std::string() : r.status().message();
}

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "in: " << (text)

TEST(UrdfImport, RpyFromRotationExactReproducesEveryRotationIncludingGimbalLock) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-util::kPi, util::kPi);
  const double h = util::kPi / 2;
  std::vector<Eigen::Vector3d> rpys = {{-h, h, 0}, {0.3, h, -1.1}, {0.7, -h, 2.0}, {h, 0, h}};
  for (int i = 0; i < 50; ++i) rpys.emplace_back(u(rng), u(rng) / 2, u(rng));
  for (const Eigen::Vector3d& rpy : rpys) {
    const Eigen::Matrix3d R = util::RotationFromRpy<double>(rpy);
    const Eigen::Matrix3d back = util::RotationFromRpy<double>(RpyFromRotationExact(R));
    EXPECT_LT((back - R).cwiseAbs().maxCoeff(), 1e-15) << rpy.transpose();
  }
}

// The imported robot against ef1.yaml: same scalars, and the same foot pose (position and
// orientation) for random joint angles and deflections on every leg.
TEST(UrdfImport, Ef1UrdfHasTheKinematicsOfEf1Yaml) {
  const RobotModel ref = LoadEf1();
  const RobotModel imp = ImportEf1();
  EXPECT_EQ(imp.name, ref.name);
  EXPECT_NEAR(imp.mass_kg, ref.mass_kg, 1e-12);
  EXPECT_LT((imp.body_p_com_m - ref.body_p_com_m).norm(), 1e-12);
  EXPECT_EQ(imp.gravity_mps2, ref.gravity_mps2);
  EXPECT_EQ(imp.bending, ref.bending);
  ASSERT_EQ(imp.num_legs(), ref.num_legs());
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int l = 0; l < ref.num_legs(); ++l) {
    const LegModel& a = imp.legs[l];
    const LegModel& b = ref.legs[l];
    EXPECT_EQ(a.name, b.name);
    ASSERT_EQ(a.num_joints(), b.num_joints());
    ASSERT_EQ(a.num_links(), b.num_links());
    for (int k = 0; k < a.num_links(); ++k) {
      EXPECT_EQ(a.links[k].name, b.links[k].name);
      EXPECT_EQ(a.links[k].length_m, b.links[k].length_m);
      EXPECT_EQ(a.links[k].k_x_N_per_m, b.links[k].k_x_N_per_m);
      EXPECT_EQ(a.links[k].k_z_N_per_m, b.links[k].k_z_N_per_m);
      EXPECT_EQ(a.links[k].slope_sign_x, b.links[k].slope_sign_x);
      EXPECT_EQ(a.links[k].slope_sign_z, b.links[k].slope_sign_z);
    }
    for (int j = 0; j < a.num_joints(); ++j) {
      EXPECT_EQ(a.joints[j].stiffness_Nm_per_rad, b.joints[j].stiffness_Nm_per_rad);
      EXPECT_NEAR(a.joints[j].lower_rad, b.joints[j].lower_rad, 1e-15);
      EXPECT_NEAR(a.joints[j].upper_rad, b.joints[j].upper_rad, 1e-15);
    }
    EXPECT_EQ(a.ankle_stiffness_Nm_per_rad, b.ankle_stiffness_Nm_per_rad);
    EXPECT_TRUE(a.closed_form_ik.valid);
    EXPECT_LT((a.body_p_shoulder_m - b.body_p_shoulder_m).norm(), 1e-15);
    for (BendingModel bend : {BendingModel::kPaperAtan, BendingModel::kEulerBernoulli})
      for (int s = 0; s < 200; ++s) {
        double q[3], w[6];
        for (double& v : q) v = 1.5 * u(rng);
        for (double& v : w) v = 0.01 * u(rng);
        const Eigen::Vector3d pa = BodyFootPosition<double>(a, bend, q, w);
        const Eigen::Vector3d pb = BodyFootPosition<double>(b, bend, q, w);
        EXPECT_LT((pa - pb).norm(), 1e-9) << a.name << " sample " << s;
        const Eigen::Matrix3d Ra = BodyFootRotation<double>(a, bend, q, w);
        const Eigen::Matrix3d Rb = BodyFootRotation<double>(b, bend, q, w);
        EXPECT_LT((Ra - Rb).cwiseAbs().maxCoeff(), 1e-9) << a.name << " sample " << s;
      }
  }
}

// The FGC compensation table (the library call of `fgc compensate`) of the imported robot equals
// ef1.yaml's: same samples, stance, forces, offsets and feet.
TEST(UrdfImport, Ef1UrdfHasTheCompensationTableOfEf1Yaml) {
  const RobotModel ref = LoadEf1();
  const RobotModel imp = ImportEf1();
  for (GaitType type : {GaitType::kAmbling, GaitType::kTrot}) {
    GaitOptions go;
    go.type = type;
    auto table = [&](const RobotModel& r) {
      std::vector<std::string> names;
      for (const LegModel& l : r.legs) names.push_back(l.name);
      const Gait g = util::ValueOrThrow(Gait::Create(go, names, NominalFeet(r)));
      CompensationTableOptions o;
      o.samples_per_phase = 2;
      return util::ValueOrThrow(BuildCompensationTable(r, g, o));
    };
    const CompensationTable ta = table(imp), tb = table(ref);
    ASSERT_EQ(ta.samples.size(), tb.samples.size());
    ASSERT_GE(tb.samples.size(), 4u);
    double max_dq = 0.0;
    for (std::size_t s = 0; s < tb.samples.size(); ++s) {
      EXPECT_EQ(ta.samples[s].t_s, tb.samples[s].t_s);
      EXPECT_EQ(ta.samples[s].balanced, tb.samples[s].balanced);
      ASSERT_EQ(ta.samples[s].legs.size(), tb.samples[s].legs.size());
      for (std::size_t l = 0; l < tb.samples[s].legs.size(); ++l) {
        const TableLegEntry& a = ta.samples[s].legs[l];
        const TableLegEntry& b = tb.samples[s].legs[l];
        EXPECT_EQ(a.stance, b.stance);
        ASSERT_EQ(a.dq_rad.size(), b.dq_rad.size());
        EXPECT_LT((a.dq_rad - b.dq_rad).cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_LT((a.q_rigid_rad - b.q_rigid_rad).cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_LT((a.q_cmd_rad - b.q_cmd_rad).cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_LT((a.force_N - b.force_N).cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_LT((a.foot_rigid_m - b.foot_rigid_m).cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_LT((a.foot_cmd_m - b.foot_cmd_m).cwiseAbs().maxCoeff(), 1e-9);
        max_dq = std::max(max_dq, b.dq_rad.cwiseAbs().maxCoeff());
      }
    }
    EXPECT_GT(max_dq, 1e-3);  // the table compensates something (the comparison can fail)
  }
}

// The imported robot file reads back to the same robot (the new elements round-trip).
TEST(UrdfImport, ImportedRobotRoundTripsThroughTheRobotFile) {
  const RobotModel imp = ImportEf1();
  const std::string text = RobotToYaml(imp);
  // Quarter turns come out exact (urdfdom's quaternions leave 1e-16 of noise).
  EXPECT_CONTAINS(text,
                  "{type: transform, xyz_m: [0.06, 0, 0], rpy_rad: [0, 0, -1.5707963267948966]}");
  EXPECT_CONTAINS(text, "rpy_rad: [-1.5707963267948966, 1.5707963267948966, 0]}");
  auto back = ParseRobotYaml(text, "imported.yaml");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(RobotToYaml(*back), text);
}

// ---------------------------------------------------------------- general chains

// One leg with transforms, joints about tilted axes and a turned deflection frame: every
// derivative path against central differences and forward-mode Jets.
LegModel GeneralLeg() {
  const std::string yaml = R"(format_version: 1
name: general
mass_kg: 1.0
legs:
  - name: L
    body_p_shoulder_m: [0.05, 0.02, 0.0]
    links:
      - {name: a, length_m: 0.07, k_x_N_per_m: 300, k_z_N_per_m: 500}
      - {name: b, length_m: 0.05, k_x_N_per_m: 400, k_z_N_per_m: 700}
    joints:
      - {name: j0, stiffness_Nm_per_rad: 10}
      - {name: j1, stiffness_Nm_per_rad: 20}
      - {name: j2, stiffness_Nm_per_rad: 30}
    chain:
      - {type: transform, xyz_m: [0.01, -0.02, 0.005], rpy_rad: [0.3, -0.5, 1.1]}
      - {type: joint, joint: 0, axis: [0.6, 0.0, 0.8]}
      - {type: transform, xyz_m: [0.0, 0.07, 0.0], rpy_rad: [-1.5707963267948966, 0.2, 0.0]}
      - {type: deflection, link: 0}
      - {type: joint, joint: 1, axis: [0, 1, 0]}
      - {type: fixed, alpha_rad: 0.4, a_m: 0.02, theta_rad: -0.3, d_m: 0.01}
      - {type: joint, joint: 2, alpha_rad: -0.7, a_m: 0.03}
      - {type: transform, xyz_m: [0.05, 0.0, -0.01], rpy_rad: [0.1, 0.2, 0.3]}
      - {type: deflection, link: 1}
      - {type: transform, xyz_m: [0.0, 0.0, -0.01], rpy_rad: [0, 0, 0]}
)";
  auto r = ParseRobotYaml(yaml, "general.yaml");
  if (!r.ok()) throw std::runtime_error(r.status().ToString());
  return r->legs[0];
}

struct State {
  double q[3];
  double w[4];
};

std::vector<State> States(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<State> s(8);
  for (State& x : s) {
    for (double& v : x.q) v = 1.2 * u(rng);
    for (double& v : x.w) v = 0.008 * u(rng);
  }
  return s;
}

// Rotation vector of a small rotation dR = R_plus R_minus^T (body axes).
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& dR) {
  const Eigen::AngleAxisd aa(dR);
  return aa.angle() * aa.axis();
}

// A rigid one-link leg with one joint (10 N m/rad) and the given chain (YAML list items).
util::Expected<RobotModel> OneJointRobot(const std::string& chain_items) {
  return ParseRobotYaml(R"(format_version: 1
name: one_joint
mass_kg: 1.0
legs:
  - name: L
    body_p_shoulder_m: [0, 0, 0]
    links: [{name: a, length_m: 0.1, k_x_N_per_m: .inf, k_z_N_per_m: .inf}]
    joints: [{name: j, stiffness_Nm_per_rad: 10}]
    chain:
)" + chain_items,
                        "one_joint.yaml");
}

TEST(GeneralChain, AxisJointTurnsAboutItsAxis) {
  // Rot(axis, q) by hand: a joint about y alone turns a point on x towards -z (right hand).
  auto r = OneJointRobot(R"(      - {type: joint, joint: 0, axis: [0, 1, 0]}
      - {type: transform, xyz_m: [0.1, 0, 0]}
      - {type: deflection, link: 0}
)");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const double q = 0.4;
  const Eigen::Vector3d p = ShoulderFootPosition<double>(r->legs[0], r->bending, &q, nullptr);
  EXPECT_NEAR(p.x(), 0.1 * std::cos(q), 1e-16);
  EXPECT_NEAR(p.y(), 0.0, 1e-16);
  EXPECT_NEAR(p.z(), -0.1 * std::sin(q), 1e-16);
}

TEST(GeneralChain, TransformIsTranslationThenRzRyRx) {
  auto r = OneJointRobot(R"(      - {type: joint, joint: 0}
      - {type: transform, xyz_m: [0.1, 0.2, 0.3], rpy_rad: [0, 0, 1.5707963267948966]}
      - {type: transform, xyz_m: [0.5, 0, 0]}
      - {type: deflection, link: 0}
)");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const double q = 0.0;
  // Yaw +90 deg: the second translation's x runs along the shoulder's +y.
  const Eigen::Vector3d p = ShoulderFootPosition<double>(r->legs[0], r->bending, &q, nullptr);
  EXPECT_LT((p - Eigen::Vector3d(0.1, 0.7, 0.3)).norm(), 1e-15);
}

TEST(GeneralChain, JacobiansMatchCentralDifferences) {
  const LegModel leg = GeneralLeg();
  const double h = 1e-6;
  for (BendingModel b : {BendingModel::kPaperAtan, BendingModel::kEulerBernoulli})
    for (const State& s : States(11)) {
      LegDerivatives d;
      ComputeLegDerivatives(leg, b, s.q, s.w, nullptr, &d);
      ASSERT_EQ(d.J.cols(), 7);
      LegJacobians J;
      ComputeLegJacobians(leg, b, s.q, s.w, &J);
      const Eigen::Vector3d p = BodyFootPosition<double>(leg, b, s.q, s.w);
      EXPECT_LT((d.body_p_foot_m - p).norm(), 1e-15);
      EXPECT_LT((d.body_R_foot - BodyFootRotation<double>(leg, b, s.q, s.w)).norm(), 1e-14);
      for (int i = 0; i < 7; ++i) {
        State plus = s, minus = s;
        (i < 4 ? plus.w[i] : plus.q[i - 4]) += h;
        (i < 4 ? minus.w[i] : minus.q[i - 4]) -= h;
        const Eigen::Vector3d fd = (BodyFootPosition<double>(leg, b, plus.q, plus.w) -
                                    BodyFootPosition<double>(leg, b, minus.q, minus.w)) /
                                   (2 * h);
        EXPECT_LT((fd - d.J.col(i)).norm(), 1e-8) << "var " << i;
        const Eigen::Vector3d an =
            i < 4 ? Eigen::Vector3d(J.J_omega.col(i)) : Eigen::Vector3d(J.J_q.col(i - 4));
        EXPECT_LT((fd - an).norm(), 1e-8) << "var " << i;
        const Eigen::Vector3d rot =
            RotationVector(BodyFootRotation<double>(leg, b, plus.q, plus.w) *
                           BodyFootRotation<double>(leg, b, minus.q, minus.w).transpose()) /
            (2 * h);
        EXPECT_LT((rot - d.J_rot.col(i)).norm(), 1e-7) << "rotation, var " << i;
      }
    }
}

TEST(GeneralChain, HessianOfForceWorkMatchesCentralDifferences) {
  const LegModel leg = GeneralLeg();
  const double h = 1e-6;
  const Eigen::Vector3d F(0.4, -0.9, -2.1);
  for (BendingModel b : {BendingModel::kPaperAtan, BendingModel::kEulerBernoulli})
    for (const State& s : States(12)) {
      LegDerivatives d;
      ComputeLegDerivatives(leg, b, s.q, s.w, &F, &d);
      ASSERT_EQ(d.H.rows(), 7);
      EXPECT_LT((d.H - d.H.transpose()).cwiseAbs().maxCoeff(), 1e-14);
      for (int i = 0; i < 7; ++i) {
        State plus = s, minus = s;
        (i < 4 ? plus.w[i] : plus.q[i - 4]) += h;
        (i < 4 ? minus.w[i] : minus.q[i - 4]) -= h;
        LegDerivatives dp, dm;
        ComputeLegDerivatives(leg, b, plus.q, plus.w, nullptr, &dp);
        ComputeLegDerivatives(leg, b, minus.q, minus.w, nullptr, &dm);
        const Eigen::Matrix<double, 7, 1> fd =
            (dp.J.transpose() * F - dm.J.transpose() * F) / (2 * h);
        for (int k = 0; k < 7; ++k) EXPECT_NEAR(d.H(k, i), fd[k], 2e-7) << "H(" << k << "," << i;
      }
    }
}

TEST(GeneralChain, JetsPassThroughAndMatchAnalyticJacobian) {
  using Jet = ceres::Jet<double, 7>;
  const LegModel leg = GeneralLeg();
  for (BendingModel b : {BendingModel::kPaperAtan, BendingModel::kEulerBernoulli})
    for (const State& s : States(13)) {
      Jet q[3], w[4];
      for (int i = 0; i < 4; ++i) w[i] = Jet(s.w[i], i);
      for (int i = 0; i < 3; ++i) q[i] = Jet(s.q[i], 4 + i);
      const Eigen::Matrix<Jet, 3, 1> p = BodyFootPosition<Jet>(leg, b, q, w);
      LegDerivatives d;
      ComputeLegDerivatives(leg, b, s.q, s.w, nullptr, &d);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(p[k].a, d.body_p_foot_m[k], 1e-15);
        for (int c = 0; c < 7; ++c) EXPECT_NEAR(p[k].v[c], d.J(k, c), 1e-13);
      }
    }
}

TEST(GeneralChain, LoaderRejectsBadAxisAndDhKeysOnAnAxisJoint) {
  const std::string base = ReadText(testing::Ef1Path());
  const std::string q3 = "{type: joint, joint: 2}";
  auto err = [&](const std::string& repl) {
    auto r = ParseRobotYaml(ReplaceNth(base, q3, repl), "ef1.yaml");
    EXPECT_FALSE(r.ok());
    return r.ok() ? std::string() : r.status().message();
  };
  EXPECT_CONTAINS(err("{type: joint, joint: 2, axis: [0, 2, 0]}"),
                  "legs[0].chain[5].axis: expected a unit vector");
  EXPECT_CONTAINS(err("{type: joint, joint: 2, axis: [0, 0, 1], d_m: 0.1}"),
                  "legs[0].chain[5].d_m: not allowed with 'axis'");
  EXPECT_CONTAINS(err("{type: transform, xyz_m: [0, 0]}"), "legs[0].chain[5].xyz_m");
  EXPECT_CONTAINS(err("{type: transform, a_m: 0.1}"), "legs[0].chain[5].a_m: unknown key");
}

// ---------------------------------------------------------------- mass, CoM, errors

// Two movable links with masses: total and CoM by hand.
const char* kTinyUrdf = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="base">
    <inertial><origin xyz="0.01 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <link name="upper">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.2"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
  </link>
  <link name="foot"/>
  <link name="slider"/>
  <joint name="hip" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0.1 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="ankle" type="fixed">
    <parent link="upper"/><child link="foot"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="slider"/>
    <origin xyz="0 -0.1 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/>
  </joint>
</robot>
)";

const char* kTinySide = R"(format_version: 1
legs:
  - name: L
    foot_link: foot
    q_nominal_rad: [0.5]
    joints:
      - {urdf_joint: hip, stiffness_Nm_per_rad: 10}
    links:
      - {name: upper, at_joint: ankle, length_m: 0.1, k_x_N_per_m: 100, k_z_N_per_m: 200}
)";

TEST(UrdfImport, MassAndCenterOfMassFromTheInertialsAtNominal) {
  auto r = ImportUrdfText(kTinyUrdf, "tiny.urdf", kTinySide, "side.yaml");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->name, "tiny");
  EXPECT_NEAR(r->mass_kg, 1.2, 1e-15);
  // base CoM (0.01, 0, 0); upper's at (0, 0.1, 0) + Rz(0.5) (0.05, 0, 0).
  const Eigen::Vector3d c_upper(0.05 * std::cos(0.5), 0.1 + 0.05 * std::sin(0.5), 0.0);
  const Eigen::Vector3d com = (1.0 * Eigen::Vector3d(0.01, 0, 0) + 0.2 * c_upper) / 1.2;
  EXPECT_LT((r->body_p_com_m - com).norm(), 1e-15);
  ASSERT_EQ(r->legs.size(), 1u);
  EXPECT_EQ(r->legs[0].joints[0].name, "hip");
  EXPECT_EQ(r->legs[0].joints[0].lower_rad, -2.0);
  EXPECT_EQ(r->legs[0].joints[0].upper_rad, 2.0);
  const double q = 0.0;
  const Eigen::Vector3d foot = BodyFootPosition<double>(r->legs[0], r->bending, &q, nullptr);
  EXPECT_LT((foot - Eigen::Vector3d(0.1, 0.1, 0)).norm(), 1e-15);
}

TEST(UrdfImport, SideFileErrorsNameFileKeyAndWhatWasExpected) {
  const std::string side = kTinySide;
  EXPECT_CONTAINS(ImportError(kTinyUrdf, ReplaceNth(side, "foot_link: foot", "foot_link: fot")),
                  "side.yaml:4: legs[0].foot_link: unknown link 'fot' (robot.urdf has links "
                  "'base', 'foot', 'slider', 'upper')");
  EXPECT_CONTAINS(ImportError(kTinyUrdf, ReplaceNth(side, "foot_link: foot", "foot_link: slider")),
                  "legs[0].foot_link: the chain to 'slider' passes joint 'slide', which is "
                  "prismatic; expected only revolute, continuous or fixed joints");
  EXPECT_CONTAINS(ImportError(kTinyUrdf, ReplaceNth(side, "urdf_joint: hip", "urdf_joint: hop")),
                  "legs[0].joints[0].urdf_joint: 'hop' is not a movable joint of the chain");
  EXPECT_CONTAINS(
      ImportError(kTinyUrdf, ReplaceNth(side, "stiffness_Nm_per_rad: 10", "stifness: 10")),
      "legs[0].joints[0].stifness: unknown key");
  EXPECT_CONTAINS(ImportError(kTinyUrdf, ReplaceNth(side, "{urdf_joint: hip, ", "{")),
                  "legs[0].joints[0].urdf_joint: missing required key");
  EXPECT_CONTAINS(ImportError(kTinyUrdf, ReplaceNth(side, ", k_z_N_per_m: 200", "")),
                  "legs[0].links[0].k_z_N_per_m: missing required key");
  EXPECT_CONTAINS(ImportError(kTinyUrdf, ReplaceNth(side, "at_joint: ankle", "at_joint: slide")),
                  "legs[0].links[0].at_joint: 'slide' is not a joint of the chain");
  EXPECT_CONTAINS(ImportError(kTinyUrdf, ReplaceNth(side, "[0.5]", "[2.5]")),
                  "legs[0].q_nominal_rad[0]: outside the joint limits of 'hip'");
  EXPECT_CONTAINS(ImportError(kTinyUrdf, ReplaceNth(side, "legs:", "leggs:")),
                  "side.yaml:2: leggs: unknown key");
  EXPECT_CONTAINS(
      ImportError(kTinyUrdf, ReplaceNth(side, "format_version: 1", "format_version: 2")),
      "format_version: unsupported version");
  // A revolute joint of the chain without an entry: its stiffness is missing.
  const std::string urdf2 = ReplaceNth(kTinyUrdf, R"(<joint name="ankle" type="fixed">)",
                                       R"(<joint name="ankle" type="continuous">)");
  EXPECT_CONTAINS(ImportError(urdf2, side),
                  "legs[0].joints: no entry for URDF joint 'ankle' (continuous, on the chain to "
                  "'foot'); expected {urdf_joint: ankle, stiffness_Nm_per_rad: ...}");
}

TEST(UrdfImport, ContinuousJointsGetPlusMinusPiUnlessTheSideFileSaysOtherwise) {
  const std::string urdf = ReplaceNth(kTinyUrdf, R"(<joint name="hip" type="revolute">)",
                                      R"(<joint name="hip" type="continuous">)");
  auto r = ImportUrdfText(urdf, "tiny.urdf", kTinySide, "side.yaml");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->legs[0].joints[0].lower_rad, -util::kPi);
  EXPECT_EQ(r->legs[0].joints[0].upper_rad, util::kPi);
  auto r2 = ImportUrdfText(urdf, "tiny.urdf",
                           ReplaceNth(kTinySide, "stiffness_Nm_per_rad: 10",
                                      "stiffness_Nm_per_rad: 10, lower_rad: -1, upper_rad: 1"),
                           "side.yaml");
  ASSERT_TRUE(r2.ok()) << r2.status().ToString();
  EXPECT_EQ(r2->legs[0].joints[0].upper_rad, 1.0);
}

TEST(UrdfImport, UrdfErrorsNameTheFile) {
  EXPECT_CONTAINS(ImportError("<robot name='x'><link name='a'/>", kTinySide),
                  "robot.urdf: not a valid URDF file");
  EXPECT_CONTAINS(ImportError("not xml at all", kTinySide), "robot.urdf: not a valid URDF file");
  auto missing = ImportUrdf("/nonexistent/robot.urdf", DataPath("robots/ef1_urdf_side.yaml"));
  ASSERT_FALSE(missing.ok());
  EXPECT_CONTAINS(missing.status().message(), "/nonexistent/robot.urdf: cannot open URDF file");
  auto no_side = ImportUrdf(DataPath("robots/ef1.urdf"), "/nonexistent/side.yaml");
  ASSERT_FALSE(no_side.ok());
  EXPECT_CONTAINS(no_side.status().message(), "/nonexistent/side.yaml: cannot open side file");
  // No inertial anywhere: no mass to take.
  const std::string massless = R"(<robot name="m"><link name="base"/><link name="foot"/>
    <joint name="hip" type="revolute"><parent link="base"/><child link="foot"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)";
  EXPECT_CONTAINS(ImportError(massless, ReplaceNth(kTinySide, "at_joint: ankle", "at_joint: hip")),
                  "robot.urdf: no link has an <inertial> mass");
}

}  // namespace
}  // namespace fgc::model
