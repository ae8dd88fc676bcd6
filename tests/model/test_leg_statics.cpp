// Leg statics: the worked example (independent numbers), the cantilever limit,
// infinite stiffness, inverse/forward/foot-force consistency, robustness.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <limits>
#include <random>

#include "fgc/model/leg_ik.h"
#include "fgc/model/leg_kinematics.h"
#include "fgc/model/leg_statics.h"
#include "test_helpers.h"

namespace fgc::model {
namespace {

using testing::LoadEf1;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Worked example. Independent sources: docs/ef1-facts.md §5 (authors'
// pipeline, trainingData row 1, RF) and tests/model/reference/worked_example.py
// (numpy, finite-difference Jacobians; run with /usr/bin/python3), which prints
//   t mm [-5.16987794 3.54396734 1.6722674 6.65140156 -0.43126947 2.47274272]
//   Q [0.27355121 0.02038455 0.13965862]  cmd foot [0.06045621 -0.0566555 -0.01526186]
// (t = [t1z, t1x, t2z, t2x, t3z, t3x]; our per-link order is [wx, wz]).
TEST(LegStatics, WorkedExampleRf) {
  RobotModel r = LoadEf1();
  const int rf = *r.RequireLeg("RF");
  const LegModel& leg = r.legs[rf];
  LegStaticsSolver solver(r, rf);
  LegState st;
  const Eigen::Vector3d target(0.115, -0.090, -0.030);  // body = shoulder (0.06,-0.06,-0.03)
  const Eigen::Vector3d F(0, 0, -2.3608);
  LegStaticsSummary s = solver.SolveInverse(target, F, &st);
  ASSERT_TRUE(s.converged) << s.BriefReport();
  EXPECT_LT(s.residual_m, 1e-10);
  EXPECT_GT(s.iterations, 0);
  EXPECT_LT(s.balance_residual, 1e-9);
  const double w_mm[6] = {3.54396734, -5.16987794, 6.65140156, 1.6722674, 2.47274272, -0.43126947};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(st.deflection_m[i] * 1e3, w_mm[i], 1e-6) << i;
  const double q_cmd[3] = {0.27355121, 0.02038455, 0.13965862};
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(st.q_cmd_rad[j], q_cmd[j], 1e-8) << j;
  const Eigen::Vector3d cmd_shoulder =
      ShoulderFootPosition<double>(leg, r.bending, st.q_cmd_rad.data(), nullptr);
  EXPECT_NEAR(cmd_shoulder.x(), 0.06045621, 1e-8);
  EXPECT_NEAR(cmd_shoulder.y(), -0.0566555, 1e-7);
  EXPECT_NEAR(cmd_shoulder.z(), -0.01526186, 1e-8);
  // Bug B1 (q3 = Q2) would give (0.06118, -0.06350, -0.013339): not what we produce.
  EXPECT_GT(std::abs(cmd_shoulder.z() - (-0.013339)), 1e-3);
  EXPECT_LT((st.body_p_foot_m - target).norm(), 1e-10);
  EXPECT_EQ(st.force_N, F);
}

// A one-link robot: a rigid base joint, a link of length L along x, its bending.
std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

RobotModel OneLinkRobot(double L, double k_x, double k_z, const std::string& bending) {
  const std::string yaml =
      "format_version: 1\nname: one-link\nmass_kg: 0.1\nbending_model: " + bending +
      "\nlegs:\n"
      "  - name: A\n"
      "    body_p_shoulder_m: [0, 0, 0]\n"
      "    links:\n"
      "      - {name: beam, length_m: " +
      Num(L) + ", k_x_N_per_m: " + Num(k_x) + ", k_z_N_per_m: " + Num(k_z) +
      "}\n"
      "    joints:\n"
      "      - {name: base, stiffness_Nm_per_rad: .inf}\n"
      "    chain:\n"
      "      - {type: joint, joint: 0}\n"
      "      - {type: fixed, a_m: " +
      Num(L) +
      "}\n"
      "      - {type: deflection, link: 0}\n";
  auto r = ParseRobotYaml(yaml, "one-link.yaml");
  if (!r.ok()) throw std::runtime_error(r.status().ToString());
  return std::move(r).value();
}

// Cantilever: tip deflection f l^3 / (3 E I) for a small force perpendicular to the
// beam (z here), with E I from a steel-ish 60 mm strip (independent of the k in the file).
TEST(LegStatics, SingleLinkMatchesCantileverFormula) {
  const double L = 0.06, E = 2.0e11, b = 0.006, h = 0.0008;
  const double I = b * h * h * h / 12.0;  // m^4
  const double EI = E * I;
  const double k = 3.0 * EI / (L * L * L);
  for (const char* bending : {"paper_atan", "euler_bernoulli"}) {
    RobotModel r = OneLinkRobot(L, 2.0 * k, k, bending);  // k_x must not matter
    EXPECT_NEAR(r.legs[0].links[0].EI_z_Nm2(), EI, 1e-12 * EI);
    LegStaticsSolver solver(r, 0);
    const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(1);
    for (double f : {1e-4, 1e-3, 1e-2}) {
      LegState st;
      LegStaticsSummary s = solver.SolveForward(q0, Eigen::Vector3d(0, 0, f), &st);
      ASSERT_TRUE(s.converged) << s.BriefReport();
      const double expected = f * L * L * L / (3.0 * EI);
      const double tip_dz = st.body_p_foot_m.z();
      EXPECT_NEAR(tip_dz, expected, 1e-3 * expected) << bending << " f=" << f;
      EXPECT_NEAR(st.deflection_m[1], expected, 1e-3 * expected);
      EXPECT_NEAR(st.body_p_foot_m.x(), L, 1e-3 * expected);  // negligible shortening
    }
  }
}

// A beam of length L across the deflection frame (along +y or -y of it, the
// chain's RotZ(theta_in) after a = L), then a rigid stub of length e along the
// beam: a foot force F across the beam loads its tip with F and a moment F e.
RobotModel BeamWithStub(double L, double e, double k, double theta_in, const std::string& bending) {
  const std::string yaml =
      "format_version: 1\nname: beam\nmass_kg: 0.1\nbending_model: " + bending +
      "\nlegs:\n  - name: A\n    body_p_shoulder_m: [0, 0, 0]\n    links:\n"
      "      - {name: beam, length_m: " +
      Num(L) + ", k_x_N_per_m: " + Num(k) + ", k_z_N_per_m: " + Num(k) +
      "}\n"
      "    joints:\n      - {name: base, stiffness_Nm_per_rad: .inf}\n"
      "    chain:\n      - {type: joint, joint: 0}\n"
      "      - {type: fixed, a_m: " +
      Num(L) + ", theta_rad: " + Num(theta_in) +
      "}\n"
      "      - {type: deflection, link: 0}\n"
      "      - {type: fixed, theta_rad: " +
      Num(-theta_in) +
      "}\n"
      "      - {type: fixed, a_m: " +
      Num(e) + "}\n";
  auto r = ParseRobotYaml(yaml, "beam.yaml");
  if (!r.ok()) throw std::runtime_error(r.status().ToString());
  return std::move(r).value();
}

// Textbook cantilever (Euler-Bernoulli, any strength-of-materials table): tip
// force F -> deflection F L^3 / 3EI, slope F L^2 / 2EI towards the force; tip
// moment M -> deflection M L^2 / 2EI. Both bending directions, both beam
// orientations. The single-mode model (theta = 1.5 w / L) reproduces the
// deflection under force + moment exactly, and the slope under a tip force.
TEST(LegStatics, EulerBernoulliMatchesTheTextbookCantilever) {
  const double L = 0.06, EI = 0.01, k = 3.0 * EI / (L * L * L), f = 1e-3;
  const double half_pi = 1.5707963267948966;
  for (double theta_in : {half_pi, -half_pi}) {
    for (int axis : {1, 2}) {  // force along shoulder y (x-bending) or z (z-bending)
      const int defl = axis == 1 ? 0 : 1;
      const Eigen::Vector3d F = f * Eigen::Vector3d::Unit(axis);
      const std::string what = "theta_in " + Num(theta_in) + " force axis " + std::to_string(axis);
      {  // tip force only: deflection and slope
        RobotModel r = BeamWithStub(L, 0.0, k, theta_in, "euler_bernoulli");
        LegStaticsSolver solver(r, 0);
        LegState st;
        ASSERT_TRUE(solver.SolveForward(Eigen::VectorXd::Zero(1), F, &st).converged) << what;
        const double w = f * L * L * L / (3.0 * EI), slope = f * L * L / (2.0 * EI);
        EXPECT_NEAR(std::abs(st.deflection_m[defl]), w, 1e-4 * w) << what;
        const double q0 = 0.0;
        const Eigen::Matrix3d R0 = BodyFootRotation<double>(r.legs[0], r.bending, &q0, nullptr);
        const Eigen::Matrix3d R1 =
            BodyFootRotation<double>(r.legs[0], r.bending, &q0, st.deflection_m.data());
        // The beam (shoulder +x) turns towards the force by the textbook slope.
        const Eigen::Vector3d beam = (R1 * R0.transpose()) * Eigen::Vector3d::UnitX();
        EXPECT_NEAR(beam.dot(F.normalized()), std::sin(slope), 1e-4 * slope) << what;
      }
      {  // force at the end of a stub e: tip force F and moment F e
        const double e = 0.03;
        RobotModel r = BeamWithStub(L, e, k, theta_in, "euler_bernoulli");
        LegStaticsSolver solver(r, 0);
        LegState st;
        ASSERT_TRUE(solver.SolveForward(Eigen::VectorXd::Zero(1), F, &st).converged) << what;
        const double w = f * L * L * L / (3.0 * EI) + f * e * L * L / (2.0 * EI);
        EXPECT_NEAR(std::abs(st.deflection_m[defl]), w, 1e-4 * w) << what;
        EXPECT_GT(st.body_p_foot_m[axis], 0.0) << what;  // the foot moves with the force
      }
    }
  }
}

// The paper's deflection transform (paper_atan) turns both directions by
// +atan(w / L) about the frame's z and x; with a beam along +-y one of the two
// slopes then points against its deflection, so a tip moment M = F e reduces
// that deflection: w = F L^3 / 3EI (1 -+ e / L). Pinned here so a change of the
// paper's formulation is deliberate (euler_bernoulli orients both, see above).
TEST(LegStatics, PaperAtanKeepsThePapersSlopeSigns) {
  const double L = 0.06, EI = 0.01, k = 3.0 * EI / (L * L * L), f = 1e-4, e = 0.03;
  const double half_pi = 1.5707963267948966;
  for (double theta_in : {half_pi, -half_pi}) {
    RobotModel r = BeamWithStub(L, e, k, theta_in, "paper_atan");
    LegStaticsSolver solver(r, 0);
    for (int axis : {1, 2}) {
      LegState st;
      ASSERT_TRUE(
          solver.SolveForward(Eigen::VectorXd::Zero(1), f * Eigen::Vector3d::Unit(axis), &st)
              .converged);
      // Beam along -y of the deflection frame (theta_in = +90 deg): x-bending
      // consistent, z-bending not; along +y the other way round.
      const bool consistent = (theta_in > 0) == (axis == 1);
      const double w = f * L * L * L / (3.0 * EI) * (1.0 + (consistent ? 1.0 : -1.0) * e / L);
      EXPECT_NEAR(std::abs(st.deflection_m[axis == 1 ? 0 : 1]), w, 2e-3 * w)
          << "theta_in " << theta_in << " axis " << axis;
    }
  }
}

TEST(LegStatics, InfiniteStiffnessIsRigidFk) {
  RobotModel r = LoadEf1();
  for (LegModel& leg : r.legs) {
    for (Link& l : leg.links) l.k_x_N_per_m = l.k_z_N_per_m = kInf;
    for (Joint& j : leg.joints) j.stiffness_Nm_per_rad = kInf;
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.4, 0.4), uf(-3, 3);
  for (int li = 0; li < r.num_legs(); ++li) {
    LegStaticsSolver solver(r, li);
    for (int k = 0; k < 10; ++k) {
      Eigen::VectorXd q(3);
      q << u(rng), u(rng), u(rng);
      const Eigen::Vector3d F(uf(rng), uf(rng), uf(rng));
      LegState st;
      LegStaticsSummary s = solver.SolveForward(q, F, &st);
      ASSERT_TRUE(s.converged) << s.BriefReport();
      EXPECT_EQ(st.deflection_m, Eigen::VectorXd::Zero(6));
      EXPECT_EQ(st.q_actual_rad, q);
      EXPECT_LT(
          (st.body_p_foot_m - BodyFootPosition<double>(r.legs[li], r.bending, q.data(), nullptr))
              .norm(),
          1e-16);
      // Inverse statics then gives the rigid IK.
      LegState inv;
      s = solver.SolveInverse(st.body_p_foot_m, F, &inv);
      ASSERT_TRUE(s.converged) << s.BriefReport();
      EXPECT_LT((inv.q_cmd_rad - q).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
  // Very stiff (finite) converges to the same: deflection ~ F/k.
  RobotModel stiff = LoadEf1();
  for (Link& l : stiff.legs[0].links) l.k_x_N_per_m = l.k_z_N_per_m = 1e9;
  for (Joint& j : stiff.legs[0].joints) j.stiffness_Nm_per_rad = 1e9;
  LegStaticsSolver solver(stiff, 0);
  LegState st;
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
  ASSERT_TRUE(solver.SolveForward(q, Eigen::Vector3d(0, 0, -2.3), &st).converged);
  EXPECT_LT(
      (st.body_p_foot_m - BodyFootPosition<double>(stiff.legs[0], stiff.bending, q.data(), nullptr))
          .norm(),
      1e-8);
}

struct Case {
  int leg;
  Eigen::Vector3d target, force;
};

std::vector<Case> RandomCases(const RobotModel& r, int per_leg, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.015, 0.015), uf(-1.0, 1.0), ufz(-3.0, 3.0);
  std::vector<Case> cases;
  for (int li = 0; li < r.num_legs(); ++li) {
    const double q0[3] = {0, 0, 0};
    const Eigen::Vector3d nominal = BodyFootPosition<double>(r.legs[li], r.bending, q0, nullptr);
    for (int k = 0; k < per_leg; ++k)
      cases.push_back({li, nominal + Eigen::Vector3d(u(rng), u(rng), u(rng)),
                       Eigen::Vector3d(uf(rng), uf(rng), ufz(rng))});
  }
  return cases;
}

TEST(LegStatics, InverseThenForwardReturnsTarget) {
  RobotModel r = LoadEf1();
  for (BendingModel b : {BendingModel::kPaperAtan, BendingModel::kEulerBernoulli}) {
    r.bending = b;
    for (const Case& c : RandomCases(r, 12, 21)) {
      LegStaticsSolver solver(r, c.leg);
      LegState inv;
      LegStaticsSummary s = solver.SolveInverse(c.target, c.force, &inv);
      ASSERT_TRUE(s.converged) << s.BriefReport();
      EXPECT_LT(s.residual_m, 1e-10);
      LegState fwd;
      s = solver.SolveForward(inv.q_cmd_rad, c.force, &fwd);
      ASSERT_TRUE(s.converged) << s.BriefReport();
      EXPECT_LT((fwd.body_p_foot_m - c.target).norm(), 1e-10) << s.BriefReport();
      EXPECT_LT((fwd.deflection_m - inv.deflection_m).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_LT((fwd.q_actual_rad - inv.q_actual_rad).cwiseAbs().maxCoeff(), 1e-10);
      // Springs balance J^T F (independent evaluation through ComputeLegJacobians).
      LegJacobians J;
      ComputeLegJacobians(r.legs[c.leg], b, fwd.q_actual_rad.data(), fwd.deflection_m.data(), &J);
      const Eigen::VectorXd JwF = J.J_omega.transpose() * c.force;
      const LegModel& leg = r.legs[c.leg];
      for (int l = 0; l < 3; ++l) {
        EXPECT_NEAR(leg.links[l].k_x_N_per_m * fwd.deflection_m[2 * l], JwF[2 * l], 1e-9);
        EXPECT_NEAR(leg.links[l].k_z_N_per_m * fwd.deflection_m[2 * l + 1], JwF[2 * l + 1], 1e-9);
      }
      const Eigen::VectorXd JqF = J.J_q.transpose() * c.force;
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(leg.joints[j].stiffness_Nm_per_rad * (fwd.q_actual_rad[j] - inv.q_cmd_rad[j]),
                    JqF[j], 1e-8);
    }
  }
}

TEST(LegStatics, FootForceRecoversForceAndItsJacobian) {
  RobotModel r = LoadEf1();
  for (const Case& c : RandomCases(r, 5, 33)) {
    LegStaticsSolver solver(r, c.leg);
    LegState inv;
    ASSERT_TRUE(solver.SolveInverse(c.target, c.force, &inv).converged);
    LegState ff;  // cold start
    LegStaticsSummary s = solver.SolveFootForce(inv.q_cmd_rad, c.target, &ff);
    ASSERT_TRUE(s.converged) << s.BriefReport();
    EXPECT_LT((ff.force_N - c.force).norm(), 1e-8) << s.BriefReport();
    EXPECT_LT(s.residual_m, 1e-10);
    // dF/dp against central differences of the solve.
    const Eigen::Matrix3d K = solver.foot_force_jacobian();
    const double h = 1e-6;
    for (int a = 0; a < 3; ++a) {
      LegState sp = ff, sm = ff;
      Eigen::Vector3d dp = Eigen::Vector3d::Zero();
      dp[a] = h;
      ASSERT_TRUE(solver.SolveFootForce(inv.q_cmd_rad, c.target + dp, &sp).converged);
      ASSERT_TRUE(solver.SolveFootForce(inv.q_cmd_rad, c.target - dp, &sm).converged);
      const Eigen::Vector3d fd = (sp.force_N - sm.force_N) / (2 * h);
      EXPECT_LT((fd - K.col(a)).norm(), 1e-5 * K.norm()) << "column " << a;
    }
    // Holding the foot displaced by d needs a surface force along d: dF/dp is the
    // leg's (symmetric positive definite) Cartesian stiffness.
    EXPECT_GT(K.trace(), 0.0);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (K + K.transpose()))
                  .eigenvalues()
                  .minCoeff(),
              0.0);
  }
}

TEST(LegStatics, ZeroForceGivesRigidIk) {
  RobotModel r = LoadEf1();
  LegStaticsSolver solver(r, 2);
  LegState st;
  const Eigen::Vector3d target(-0.12, 0.085, -0.025);
  ASSERT_TRUE(solver.SolveInverse(target, Eigen::Vector3d::Zero(), &st).converged);
  Eigen::VectorXd q;
  ASSERT_TRUE(SolveRigidIk(r.legs[2], target, {}, &q).ok());
  EXPECT_LT((st.q_cmd_rad - q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(st.deflection_m.cwiseAbs().maxCoeff(), 1e-15);
}

TEST(LegStatics, WarmStartAndIndependentCopies) {
  RobotModel r = LoadEf1();
  LegStaticsSolver a(r, 1);
  LegStaticsSolver b = a;  // copy: own workspace
  const Eigen::Vector3d target(0.115, -0.090, -0.030), F(0, 0, -2.3608);
  LegState sa, sb;
  LegStaticsSummary cold = a.SolveInverse(target, F, &sa);
  ASSERT_TRUE(cold.converged);
  ASSERT_TRUE(b.SolveFootForce(sa.q_cmd_rad, target, &sb).converged);
  const Eigen::Matrix3d Kb = b.foot_force_jacobian();
  EXPECT_EQ(a.foot_force_jacobian(), Eigen::Matrix3d::Zero());  // a never solved a foot force
  EXPECT_NE(Kb, Eigen::Matrix3d::Zero());
  // Warm start from the previous solution: converges immediately.
  LegStaticsSummary warm = a.SolveInverse(target, F, &sa);
  ASSERT_TRUE(warm.converged);
  EXPECT_LE(warm.iterations, 1);
  EXPECT_LT(warm.iterations, cold.iterations);
  // A nearby target from the warm start.
  LegStaticsSummary near = a.SolveInverse(target + Eigen::Vector3d(0.002, 0, 0.001), F, &sa);
  ASSERT_TRUE(near.converged);
  EXPECT_LE(near.iterations, cold.iterations);
}

// Model validity (issue 12 item 5): a soft joint turned past its limit, or a link bent
// past the small-deflection range, is not a converged equilibrium. A 0.01 N m/rad hip under
// 2 N with a ~0.1 m lever turns by ~20 rad; 0.5 N/m links under 1 N bend by ~2 m.
TEST(LegStatics, EquilibriaOutsideTheModelsValidityAreNotConverged) {
  RobotModel soft = LoadEf1();
  for (Joint& j : soft.legs[1].joints) j.stiffness_Nm_per_rad = 0.01;
  LegStaticsSolver s(soft, 1);
  LegState st;
  LegStaticsSummary sum =
      s.SolveInverse(Eigen::Vector3d(0.115, -0.090, -0.030), Eigen::Vector3d(0, 0, -2.3608), &st);
  EXPECT_FALSE(sum.converged);
  EXPECT_FALSE(sum.valid);
  EXPECT_EQ(sum.status.code(), util::StatusCode::kInfeasible);
  EXPECT_NE(sum.status.message().find("leg RF: joint q"), std::string::npos)
      << sum.status.message();
  EXPECT_NE(sum.status.message().find("outside its limits"), std::string::npos);
  EXPECT_TRUE(st.q_cmd_rad.allFinite());

  RobotModel floppy = LoadEf1();
  for (Link& l : floppy.legs[0].links) l.k_x_N_per_m = l.k_z_N_per_m = 0.5;
  LegStaticsSolver f(floppy, 0);
  sum = f.SolveForward(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -1.0), &st);
  EXPECT_FALSE(sum.converged);
  EXPECT_FALSE(sum.valid);
  EXPECT_NE(sum.status.message().find("tip deflection"), std::string::npos) << sum.status.message();
  // The same robot under a load it can carry stays valid: 2 mN -> a few mm on 60 mm links.
  sum = f.SolveForward(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -0.002), &st);
  EXPECT_TRUE(sum.converged) << sum.BriefReport();
  EXPECT_TRUE(sum.valid);
  // The limit is an option: off (inf), the far equilibrium is reported as converged.
  LegStaticsOptions off;
  off.max_deflection_ratio = kInf;
  LegStaticsSolver g(floppy, 0, off);
  st = LegState{};
  sum = g.SolveForward(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -0.05), &st);
  EXPECT_TRUE(sum.valid);
}

TEST(LegStatics, FailuresAreStatusesNeverNaN) {
  RobotModel r = LoadEf1();
  LegStaticsSolver solver(r, 0);
  LegState st;
  LegStaticsSummary s =
      solver.SolveInverse(Eigen::Vector3d(0.4, 0.3, -0.1), Eigen::Vector3d(0, 0, -2), &st);
  EXPECT_FALSE(s.converged);
  EXPECT_FALSE(s.status.ok());
  EXPECT_EQ(s.status.code(), util::StatusCode::kUnreachable) << s.status.ToString();
  EXPECT_TRUE(st.q_cmd_rad.allFinite());
  EXPECT_TRUE(st.deflection_m.allFinite());
  EXPECT_TRUE(st.body_p_foot_m.allFinite());

  s = solver.SolveInverse(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::Zero(), &st);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.status.code(), util::StatusCode::kInvalidArgument);

  // A rigid leg cannot produce a force for an off-FK foot: singular, reported.
  RobotModel rigid = LoadEf1();
  for (Link& l : rigid.legs[0].links) l.k_x_N_per_m = l.k_z_N_per_m = kInf;
  for (Joint& j : rigid.legs[0].joints) j.stiffness_Nm_per_rad = kInf;
  LegStaticsSolver rs(rigid, 0);
  LegState rst;
  s = rs.SolveFootForce(Eigen::VectorXd::Zero(3), Eigen::Vector3d(0.115, 0.09, -0.029), &rst);
  EXPECT_FALSE(s.converged);
  EXPECT_TRUE(rst.force_N.allFinite());
  EXPECT_TRUE(rst.body_p_foot_m.allFinite());
}

}  // namespace
}  // namespace fgc::model
