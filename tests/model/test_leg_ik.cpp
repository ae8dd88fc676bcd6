// Rigid IK: the facts' IK values, FK/IK round trips (closed form and numeric),
// unreachable targets reported as status (never NaN).
#include <gtest/gtest.h>

#include <random>

#include "fgc/model/leg_ik.h"
#include "fgc/model/leg_kinematics.h"
#include "test_helpers.h"

namespace fgc::model {
namespace {

using testing::LoadEf1;

Eigen::Vector3d BodyFromShoulder(const LegModel& leg, const Eigen::Vector3d& s) {
  return leg.body_R_shoulder * s + leg.body_p_shoulder_m;
}

// docs/ef1-facts.md §2: IK at the test.cpp pose (+-70, +-65.5, -30) mm, in rad:
// LF and RH (0, -0.1732, +0.2801); RF and LH (0, +0.1732, -0.2801);
// main.cpp pose LF (70, 65.5, -21) mm -> (0.1411, -0.1685, 0.2143), RF = -LF.
// Those are the authors' C++ angles; on RF and RH the C++ uses q1_cpp = -q1_DH,
// so in the DH convention of ef1.yaml RF = (0.1411, 0.1685, -0.2143) there.
TEST(LegIk, FactsClosedFormValues) {
  RobotModel r = LoadEf1();
  struct Case {
    const char* leg;
    Eigen::Vector3d shoulder_mm;
    Eigen::Vector3d q;
  } cases[] = {
      {"LF", {70, 65.5, -30}, {0, -0.1732, 0.2801}},
      {"RH", {-70, -65.5, -30}, {0, -0.1732, 0.2801}},
      {"RF", {70, -65.5, -30}, {0, 0.1732, -0.2801}},
      {"LH", {-70, 65.5, -30}, {0, 0.1732, -0.2801}},
      {"LF", {70, 65.5, -21}, {0.1411, -0.1685, 0.2143}},
      {"RF", {70, -65.5, -21}, {0.1411, 0.1685, -0.2143}},
  };
  for (const Case& c : cases) {
    const LegModel& leg = r.legs[*r.RequireLeg(c.leg)];
    Eigen::VectorXd q;
    IkSummary s;
    util::Status st = SolveRigidIk(leg, BodyFromShoulder(leg, c.shoulder_mm * 1e-3), {}, &q, &s);
    ASSERT_TRUE(st.ok()) << st.ToString();
    EXPECT_TRUE(s.closed_form);
    EXPECT_LT((q - c.q).cwiseAbs().maxCoeff(), 1e-4) << c.leg << " q = " << q.transpose();
  }
}

class LegIkRoundTrip : public ::testing::TestWithParam<bool> {};

TEST_P(LegIkRoundTrip, RandomReachableTargetsAllLegs) {
  const bool closed_form = GetParam();
  RobotModel r = LoadEf1();
  std::mt19937 rng(11);
  // |q| <= 0.45: the closed form's branch (checked in numpy: 2000 samples/leg)
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  IkOptions opt;
  opt.prefer_closed_form = closed_form;
  for (const LegModel& leg : r.legs) {
    for (int k = 0; k < 40; ++k) {
      const double q_true[3] = {u(rng), u(rng), u(rng)};
      const Eigen::Vector3d target = BodyFootPosition<double>(leg, r.bending, q_true, nullptr);
      Eigen::VectorXd q = leg.q_nominal_rad;
      IkSummary s;
      util::Status st = SolveRigidIk(leg, target, opt, &q, &s);
      ASSERT_TRUE(st.ok()) << leg.name << ": " << st.ToString();
      EXPECT_EQ(s.closed_form, closed_form);
      EXPECT_TRUE(s.converged);
      const Eigen::Vector3d back = BodyFootPosition<double>(leg, r.bending, q.data(), nullptr);
      EXPECT_LT((back - target).norm(), 1e-12) << leg.name << " " << s.BriefReport();
      EXPECT_LE(s.residual_m, 1e-12);
      if (closed_form) {  // the facts' branch holds around the nominal pose: same angles back
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(q[i], q_true[i], 1e-9) << leg.name;
      }
    }
  }
}
INSTANTIATE_TEST_SUITE_P(ClosedFormAndNumeric, LegIkRoundTrip, ::testing::Values(true, false));

TEST(LegIk, UnreachableIsAStatusNotNaN) {
  RobotModel r = LoadEf1();
  for (bool closed_form : {true, false}) {
    IkOptions opt;
    opt.prefer_closed_form = closed_form;
    for (const LegModel& leg : r.legs) {
      // Max reach from the shoulder is sqrt(L1^2+L2^2+L3^2+2 L1 L2) = 0.1237 m.
      for (const Eigen::Vector3d& s_target :
           {Eigen::Vector3d(0.2, 0.1, -0.05), Eigen::Vector3d(0.0, 0.0, -0.01)}) {
        Eigen::VectorXd q = leg.q_nominal_rad;
        IkSummary sum;
        util::Status st = SolveRigidIk(leg, BodyFromShoulder(leg, s_target), opt, &q, &sum);
        EXPECT_EQ(st.code(), util::StatusCode::kUnreachable) << leg.name << " " << st.ToString();
        EXPECT_NE(st.message().find("unreachable"), std::string::npos);
        EXPECT_FALSE(sum.converged);
        EXPECT_TRUE(std::isfinite(sum.residual_m));
        EXPECT_GT(sum.residual_m, 1e-3);
        EXPECT_TRUE(q.allFinite());
      }
    }
  }
  // Distance to the workspace reported by the closed form: 0.2 m along x -> 0.2 - 0.1237.
  const LegModel& lf = r.legs[0];
  Eigen::VectorXd q;
  IkSummary sum;
  ASSERT_FALSE(SolveRigidIk(lf, BodyFromShoulder(lf, {0.2, 0, 0}), {}, &q, &sum).ok());
  EXPECT_NEAR(sum.residual_m, 0.2 - std::sqrt(0.0036 + 0.0036 + 0.0009 + 2 * 0.0036), 1e-12);
}

TEST(LegIk, NonFiniteTargetIsInvalid) {
  RobotModel r = LoadEf1();
  Eigen::VectorXd q;
  util::Status st = SolveRigidIk(r.legs[0], Eigen::Vector3d(NAN, 0, 0), {}, &q);
  EXPECT_EQ(st.code(), util::StatusCode::kInvalidArgument);
}

// A generic chain without a closed form (a 4-joint redundant leg built in the test).
TEST(LegIk, NumericIkOnRedundantChain) {
  const char* yaml = R"(
format_version: 1
name: snake
mass_kg: 0.1
legs:
  - name: S
    body_p_shoulder_m: [0, 0, 0]
    links:
      - {name: a, length_m: 0.05, k_x_N_per_m: 100, k_z_N_per_m: 100}
      - {name: b, length_m: 0.05, k_x_N_per_m: 100, k_z_N_per_m: 100}
    joints:
      - {name: j0, stiffness_Nm_per_rad: 10}
      - {name: j1, stiffness_Nm_per_rad: 10}
      - {name: j2, stiffness_Nm_per_rad: 10}
      - {name: j3, stiffness_Nm_per_rad: 10}
    chain:
      - {type: joint, joint: 0}
      - {type: joint, joint: 1, alpha_rad: 1.5707963267948966}
      - {type: fixed, a_m: 0.05}
      - {type: deflection, link: 0}
      - {type: joint, joint: 2}
      - {type: joint, joint: 3, alpha_rad: -1.5707963267948966}
      - {type: fixed, a_m: 0.05}
      - {type: deflection, link: 1}
)";
  auto robot = ParseRobotYaml(yaml, "snake.yaml");
  ASSERT_TRUE(robot.ok()) << robot.status().ToString();
  const LegModel& leg = robot->legs[0];
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 20; ++k) {
    const double qt[4] = {u(rng), u(rng), u(rng), u(rng)};
    const Eigen::Vector3d target = BodyFootPosition<double>(leg, robot->bending, qt, nullptr);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
    IkSummary s;
    ASSERT_TRUE(SolveRigidIk(leg, target, {}, &q, &s).ok()) << s.BriefReport();
    EXPECT_FALSE(s.closed_form);
    EXPECT_LT((BodyFootPosition<double>(leg, robot->bending, q.data(), nullptr) - target).norm(),
              1e-12);
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  EXPECT_EQ(SolveRigidIk(leg, Eigen::Vector3d(0.2, 0, 0), {}, &q).code(),
            util::StatusCode::kUnreachable);
}

}  // namespace
}  // namespace fgc::model
