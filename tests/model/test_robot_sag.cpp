// Whole-robot sag: symmetry, stiffness scaling, force/moment balance at the
// solution, anchors respected, sizes of the EF-I ceiling sag, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fgc/model/robot_sag.h"
#include "fgc/util/units.h"
#include "test_helpers.h"

namespace fgc::model {
namespace {

using testing::LoadEf1;

SagProblem NominalProblem(const RobotModel& r, std::vector<bool> stance) {
  SagProblem p;
  for (const LegModel& leg : r.legs) p.q_cmd_rad.push_back(leg.q_nominal_rad);
  p.stance = std::move(stance);
  return p;
}

SagResult Solve(const RobotModel& r, const SagProblem& p, double angle_deg) {
  SagOptions o;
  o.climbing_angle_rad = angle_deg / util::kDegPerRad;
  auto res = SolveSag(r, p, o);
  if (!res.ok()) throw std::runtime_error(res.status().ToString());
  return std::move(res).value();
}

// Independent re-check of the equilibrium from the reported feet and forces.
void ExpectBalanced(const RobotModel& r, const SagProblem& p, const SagResult& s,
                    double angle_deg) {
  const Eigen::Vector3d W =
      (r.mass_kg + p.payload_kg) * (s.nominal_R_body.transpose() * r.gravity_mps2 *
                                    Eigen::Vector3d(-std::sin(angle_deg / util::kDegPerRad), 0,
                                                    -std::cos(angle_deg / util::kDegPerRad)));
  Eigen::Vector3d force = W, moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < r.num_legs(); ++i) {
    if (!p.stance[i]) {
      EXPECT_EQ(s.foot_forces_N[i], Eigen::Vector3d::Zero());
      continue;
    }
    const Eigen::Vector3d& foot = s.legs[i].body_p_foot_m;
    force += s.foot_forces_N[i];
    moment += (foot - r.body_p_com_m).cross(s.foot_forces_N[i]);
    // The foot stays on its anchor (rigid FK of q_cmd at the nominal pose).
    const Eigen::Vector3d anchor =
        BodyFootPosition<double>(r.legs[i], r.bending, p.q_cmd_rad[i].data(), nullptr);
    EXPECT_LT((s.nominal_R_body * foot + s.nominal_p_body_m - anchor).norm(), 1e-12);
  }
  EXPECT_LT(force.cwiseAbs().maxCoeff(), 1e-9) << force.transpose();
  EXPECT_LT(moment.cwiseAbs().maxCoeff(), 1e-9) << moment.transpose();
}

// Each stance leg re-solved on its own by forward statics (SolveForward: joint
// commands and the reported foot force in, deflected foot out; a different
// Newton problem than the sag's SolveFootForce): its deflected foot, carried by
// the reported body pose, lands on the anchor, and its deflections are the
// reported ones. With ExpectBalanced this makes the reported pose a true
// equilibrium of the whole robot, so the sag's size is pinned, not only bounded.
void ExpectLegsReSolve(const RobotModel& r, const SagProblem& p, const SagResult& s) {
  for (int i = 0; i < r.num_legs(); ++i) {
    if (!p.stance[i]) continue;
    LegStaticsSolver solver(r, i);
    LegState st;
    const LegStaticsSummary sum = solver.SolveForward(p.q_cmd_rad[i], s.foot_forces_N[i], &st);
    ASSERT_TRUE(sum.converged) << r.legs[i].name << " " << sum.BriefReport();
    const Eigen::Vector3d anchor =
        BodyFootPosition<double>(r.legs[i], r.bending, p.q_cmd_rad[i].data(), nullptr);
    EXPECT_LT((s.nominal_R_body * st.body_p_foot_m + s.nominal_p_body_m - anchor).norm(), 1e-10)
        << r.legs[i].name;
    EXPECT_LT((st.deflection_m - s.legs[i].deflection_m).norm(), 1e-10) << r.legs[i].name;
    EXPECT_LT((st.q_actual_rad - s.legs[i].q_actual_rad).norm(), 1e-10) << r.legs[i].name;
  }
}

// EF-I is centrally symmetric (LF <-> RH, RF <-> LH by a half turn about z; paper:
// "central symmetric distribution of its four legs"). With the paper's deflection
// pseudo-joints the legs are not mirror images (the axial wx comes with a z rotation
// whose sense follows the DH frames; docs/model.md), so the 4-leg sag has zero roll
// and pitch but may yaw slightly, and diagonal legs share the load equally.
TEST(RobotSag, SymmetricStanceOnCeilingHasNoTilt) {
  RobotModel r = LoadEf1();
  SagProblem p = NominalProblem(r, {true, true, true, true});
  SagResult s = Solve(r, p, 180);
  EXPECT_TRUE(s.converged);
  EXPECT_LT(s.residual, 1e-10);
  EXPECT_NEAR(s.rpy_rad.x(), 0.0, 1e-10);  // no roll
  EXPECT_NEAR(s.rpy_rad.y(), 0.0, 1e-10);  // no pitch
  EXPECT_LT(std::abs(s.rpy_rad.z()) * util::kDegPerRad, 0.5);
  EXPECT_NEAR(s.com_offset_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(s.com_offset_m.y(), 0.0, 1e-12);
  EXPECT_GT(s.com_offset_m.z(), 1e-3);  // hangs away from the ceiling (+z)
  // Half-turn symmetry of the loads: F_RH = Rz(pi) F_LF, F_LH = Rz(pi) F_RF.
  const Eigen::Vector3d half(-1, -1, 1);
  EXPECT_LT((s.foot_forces_N[3] - half.cwiseProduct(s.foot_forces_N[0])).norm(), 1e-9);
  EXPECT_LT((s.foot_forces_N[2] - half.cwiseProduct(s.foot_forces_N[1])).norm(), 1e-9);
  for (int i = 0; i < 4; ++i) EXPECT_LT(s.foot_forces_N[i].z(), 0.0);  // the surface pulls
  ExpectBalanced(r, p, s, 180);
  ExpectLegsReSolve(r, p, s);
}

// A mirror-symmetric variant: rigid links, compliant joints (comp.m of facts
// section 6 used 0.5 N m/rad). A vertical load on a left-right symmetric robot
// gives zero roll, on a fore-aft symmetric one zero pitch.
TEST(RobotSag, MirrorSymmetricRobotGivesZeroRollOrPitch) {
  RobotModel r = LoadEf1();
  for (LegModel& leg : r.legs) {
    for (Link& l : leg.links)
      l.k_x_N_per_m = l.k_z_N_per_m = std::numeric_limits<double>::infinity();
    for (Joint& j : leg.joints) j.stiffness_Nm_per_rad = 0.5;
  }
  SagProblem p = NominalProblem(r, {true, true, true, true});
  for (double angle : {0.0, 180.0}) {
    r.body_p_com_m.setZero();
    SagResult s = Solve(r, p, angle);
    EXPECT_NEAR(s.rpy_rad.norm(), 0.0, 1e-10);
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(s.foot_forces_N[i].z(), std::cos(angle / util::kDegPerRad) * r.mass_kg * 9.8 / 4,
                  1e-9);
    ExpectBalanced(r, p, s, angle);
    ExpectLegsReSolve(r, p, s);

    r.body_p_com_m = Eigen::Vector3d(0.015, 0, 0);  // left-right symmetric only
    s = Solve(r, p, angle);
    EXPECT_NEAR(s.rpy_rad.x(), 0.0, 1e-10) << angle;
    EXPECT_GT(std::abs(s.rpy_rad.y()), 1e-3) << angle;
    EXPECT_NEAR(s.com_offset_m.y(), 0.0, 1e-12);
    ExpectBalanced(r, p, s, angle);
    ExpectLegsReSolve(r, p, s);

    r.body_p_com_m = Eigen::Vector3d(0, 0.01, 0);  // fore-aft symmetric only
    s = Solve(r, p, angle);
    EXPECT_NEAR(s.rpy_rad.y(), 0.0, 1e-10) << angle;
    EXPECT_GT(std::abs(s.rpy_rad.x()), 1e-3) << angle;
    EXPECT_NEAR(s.com_offset_m.x(), 0.0, 1e-12);
    ExpectBalanced(r, p, s, angle);
    ExpectLegsReSolve(r, p, s);
  }
}

TEST(RobotSag, ThreeLegCeilingStanceSagsMillimetresAndDegrees) {
  RobotModel r = LoadEf1();
  SagProblem p = NominalProblem(r, {false, true, true, true});  // LF swings (docs/ef1-facts.md §4)
  SagResult s = Solve(r, p, 180);
  ASSERT_TRUE(s.converged) << s.BriefReport();
  ExpectBalanced(r, p, s, 180);
  ExpectLegsReSolve(r, p, s);
  // The two checks above pin the reported sag (balance of the body with its own
  // gravity and cross products; every leg's equilibrium through SolveForward, whose
  // statics tests/calib/test_reference_chain.cpp anchors against an independent
  // implementation). The bounds below only guard the order of magnitude.
  // docs/ef1-facts.md §6 (comp.m, rigid links, other geometry): a few degrees, ~8 mm.
  EXPECT_GT(s.com_offset_m.z(), 2e-3) << s.BriefReport();
  EXPECT_LT(s.com_offset_m.z(), 40e-3) << s.BriefReport();
  EXPECT_GT(std::max(std::abs(s.rpy_rad.x()), std::abs(s.rpy_rad.y())) * util::kDegPerRad, 0.5)
      << s.BriefReport();
  EXPECT_LT(s.rpy_rad.cwiseAbs().maxCoeff() * util::kDegPerRad, 30.0) << s.BriefReport();
  // The diagonal (RH) leg carries the least vertical load, as in the QP of docs/ef1-facts.md §4.
  EXPECT_LT(std::abs(s.foot_forces_N[3].z()), std::abs(s.foot_forces_N[1].z()));
  // The swing leg hangs at its rigid FK.
  EXPECT_LT((s.legs[0].body_p_foot_m -
             BodyFootPosition<double>(r.legs[0], r.bending, p.q_cmd_rad[0].data(), nullptr))
                .norm(),
            1e-15);
}

TEST(RobotSag, StifferLinksSagLess) {
  RobotModel r = LoadEf1();
  SagProblem p = NominalProblem(r, {false, true, true, true});
  SagResult soft = Solve(r, p, 180);
  RobotModel stiff = r;
  for (LegModel& leg : stiff.legs)
    for (Link& l : leg.links) l.k_x_N_per_m *= 2, l.k_z_N_per_m *= 2;
  SagResult hard = Solve(stiff, p, 180);
  EXPECT_LT(hard.com_offset_m.norm(), soft.com_offset_m.norm());
  EXPECT_LT(hard.rpy_rad.norm(), soft.rpy_rad.norm());
  // Nearly linear: twice the stiffness, about half the sag (joints stay at 3e4).
  const double ratio = hard.com_offset_m.z() / soft.com_offset_m.z();
  EXPECT_GT(ratio, 0.4);
  EXPECT_LT(ratio, 0.65);
  ExpectBalanced(stiff, p, hard, 180);
}

TEST(RobotSag, WallAndPayload) {
  RobotModel r = LoadEf1();
  SagProblem p = NominalProblem(r, {true, true, true, true});
  SagResult s = Solve(r, p, 90);       // gravity along -x
  EXPECT_LT(s.com_offset_m.x(), 0.0);  // slides down the wall
  ExpectBalanced(r, p, s, 90);
  ExpectLegsReSolve(r, p, s);
  p.payload_kg = 0.2;
  SagResult heavy = Solve(r, p, 90);
  EXPECT_LT(heavy.com_offset_m.x(), s.com_offset_m.x());
  ExpectBalanced(r, p, heavy, 90);
  ExpectLegsReSolve(r, p, heavy);
}

TEST(RobotSag, ExplicitAnchorsAndCommands) {
  RobotModel r = LoadEf1();
  SagProblem p = NominalProblem(r, {true, true, true, false});
  // Commands off nominal, anchors where the rigid feet would be: same as default anchors.
  for (int i = 0; i < 4; ++i) p.q_cmd_rad[i] = Eigen::Vector3d(0.05 * i, -0.03, 0.04);
  SagResult a = Solve(r, p, 180);
  for (int i = 0; i < 4; ++i)
    p.nominal_body_p_anchor_m.push_back(
        BodyFootPosition<double>(r.legs[i], r.bending, p.q_cmd_rad[i].data(), nullptr));
  SagResult b = Solve(r, p, 180);
  EXPECT_LT((a.rpy_rad - b.rpy_rad).norm(), 1e-12);
  EXPECT_LT((a.com_offset_m - b.com_offset_m).norm(), 1e-12);
  ExpectBalanced(r, p, b, 180);
}

TEST(RobotSag, InvalidProblems) {
  RobotModel r = LoadEf1();
  SagProblem p = NominalProblem(r, {false, false, false, false});
  EXPECT_EQ(SolveSag(r, p).status().code(), util::StatusCode::kInvalidArgument);
  p = NominalProblem(r, {true, true, true});
  EXPECT_EQ(SolveSag(r, p).status().code(), util::StatusCode::kInvalidArgument);
  p = NominalProblem(r, {true, true, true, true});
  p.q_cmd_rad[2] = Eigen::VectorXd::Zero(2);
  auto res = SolveSag(r, p);
  EXPECT_EQ(res.status().code(), util::StatusCode::kInvalidArgument);
  EXPECT_NE(res.status().message().find("LH"), std::string::npos);
  // One stance leg cannot hold the body's rotation about its point foot.
  p = NominalProblem(r, {true, false, false, false});
  EXPECT_FALSE(SolveSag(r, p).ok());
}

}  // namespace
}  // namespace fgc::model
