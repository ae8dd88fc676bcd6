// Force distribution (paper eq. 5) against an independent numpy solution
// (tests/fgc/reference/force_qp.py), plus physical and status checks.
#include <gtest/gtest.h>

#include <cmath>

#include "fgc/force_distribution.h"
#include "fgc/util/units.h"

using namespace fgc;

namespace {

// EF-I as far as the QP needs it: mass, g, CoM, leg names.
model::RobotModel Ef1() {
  model::RobotModel r;
  r.name = "EF-I";
  r.mass_kg = 0.487;
  r.gravity_mps2 = 9.8;
  for (const char* n : {"LF", "RF", "LH", "RH"}) {
    model::LegModel leg;
    leg.name = n;
    r.legs.push_back(leg);
  }
  return r;
}

LegVectors NominalFeet() {
  LegVectors p = ZeroLegVectors();
  p[0] = {0.115, 0.090, -0.030};
  p[1] = {0.115, -0.090, -0.030};
  p[2] = {-0.115, 0.090, -0.030};
  p[3] = {-0.115, -0.090, -0.030};
  return p;
}

StanceSet Stance(std::initializer_list<int> legs) {
  StanceSet s;
  for (int i : legs) s.Set(i);
  return s;
}
}  // namespace

TEST(ForceDistribution, CeilingLfSwingMatchesNumpyReference) {
  model::RobotModel robot = Ef1();
  ForceDistributor dist(robot);
  LegVectors f;
  ForceDistributionSummary s = dist.Solve(Stance({1, 2, 3}), NominalFeet(), &f);
  ASSERT_TRUE(s.status.ok()) << s.BriefReport();
  // tests/fgc/reference/force_qp.py (normal equations, bounds inactive).
  EXPECT_NEAR(f[1].z(), -2.304610327168, 1e-9);
  EXPECT_NEAR(f[2].z(), -2.257290747195, 1e-9);
  EXPECT_NEAR(f[3].z(), -0.2061370245630, 1e-9);
  EXPECT_NEAR(f[1].x(), -1.923250068597e-04, 1e-12);
  EXPECT_NEAR(f[2].y(), -2.150138745978e-04, 1e-12);
  EXPECT_TRUE(f[0].isZero());
  EXPECT_NEAR(s.wrench_residual_norm, 0.029562866114555567, 1e-9);
  EXPECT_LT(s.kkt_residual, 1e-9);
  EXPECT_EQ(s.num_variables, 9);
  for (int i = 0; i < 4; ++i)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(s.active[i][a], BoundState::kFree);
}

TEST(ForceDistribution, FourFeetShareEquallyAndSumToTheWeight) {
  model::RobotModel robot = Ef1();
  ForceDistributor dist(robot);
  LegVectors f;
  ForceDistributionSummary s = dist.Solve(StanceSet::All(4), NominalFeet(), &f);
  ASSERT_TRUE(s.status.ok());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f[i].z(), -1.192553723138, 1e-9);
  // Weight on the ceiling is +z in the body frame: the feet are pulled (-z).
  EXPECT_NEAR(dist.weight_N().z(), 0.487 * 9.8, 1e-12);
}

TEST(ForceDistribution, LargeSApproachesExactBalance) {
  model::RobotModel robot = Ef1();
  ForceDistributionOptions o;
  o.SetScalarS(1e7);
  ForceDistributor dist(robot, o);
  LegVectors f;
  ForceDistributionSummary s = dist.Solve(Stance({1, 2, 3}), NominalFeet(), &f);
  ASSERT_TRUE(s.status.ok());
  EXPECT_LT(s.wrench_residual_norm, 1e-5);
  // Exact statics of 3 feet with moments about the CoM: RH (diagonal) ~ 0.
  Eigen::Vector3d sum = f[1] + f[2] + f[3];
  EXPECT_NEAR(sum.z(), -0.487 * 9.8, 1e-5);
}

TEST(ForceDistribution, WallGravityAlongMinusX) {
  model::RobotModel robot = Ef1();
  ForceDistributionOptions o;
  o.climbing_angle_rad = util::kPi / 2;
  ForceDistributor dist(robot, o);
  LegVectors f;
  ASSERT_TRUE(dist.Solve(Stance({1, 2, 3}), NominalFeet(), &f).status.ok());
  // force_qp.py, wall case.
  EXPECT_NEAR(f[1].x(), 1.443836991175, 1e-9);
  EXPECT_NEAR(f[3].z(), 0.547620143078, 1e-9);
}

TEST(ForceDistribution, TightBoundsCannotCarryTheWeight) {
  model::RobotModel robot = Ef1();
  ForceDistributionOptions o;
  o.lower_N.setConstant(-1.0);  // 3 feet x 1 N < 4.77 N
  o.upper_N.setConstant(1.0);
  ForceDistributor dist(robot, o);
  LegVectors f;
  ForceDistributionSummary s = dist.Solve(Stance({1, 2, 3}), NominalFeet(), &f);
  EXPECT_TRUE(s.converged);                                   // the QP optimum exists ...
  EXPECT_EQ(s.status.code(), util::StatusCode::kInfeasible);  // ... but cannot balance
  EXPECT_GT(s.min_wrench_residual, 1.0);
  EXPECT_NE(s.status.message().find("RF,LH,RH"), std::string::npos) << s.status.message();
  int active = 0;
  for (int i = 1; i < 4; ++i) active += s.active[i][2] == BoundState::kLower;
  EXPECT_EQ(active, 3);
}

TEST(ForceDistribution, FloorAboveTheNeededPullIsInfeasibleButFourFeetFit) {
  model::RobotModel robot = Ef1();
  ForceDistributionOptions o;
  o.lower_N.setConstant(-2.0);  // the regularised optimum wants -2.30 N on RF/LH
  ForceDistributor dist(robot, o);
  LegVectors f;
  ForceDistributionSummary s = dist.Solve(Stance({1, 2, 3}), NominalFeet(), &f);
  EXPECT_TRUE(s.converged);
  EXPECT_LT(s.kkt_residual, 1e-9);
  EXPECT_EQ(f[1].z(), -2.0);
  // Exact balance needs ~ -2.39 N on RF and LH (CoM on their diagonal):
  // impossible with a -2 N floor, so this is infeasible too.
  EXPECT_EQ(s.status.code(), util::StatusCode::kInfeasible);
  // With all four feet, -1.19 N each fits.
  ForceDistributionSummary s4 = dist.Solve(StanceSet::All(4), NominalFeet(), &f);
  EXPECT_TRUE(s4.status.ok()) << s4.status.message();
}

TEST(ForceDistribution, NonConvexAndEmptyStanceReported) {
  model::RobotModel robot = Ef1();
  ForceDistributor dist(robot);
  LegVectors f;
  EXPECT_EQ(dist.Solve(StanceSet(), NominalFeet(), &f).status.code(),
            util::StatusCode::kInfeasible);
  ForceDistributionOptions o;
  o.alpha = 0.0;  // A^T S A is singular for 9 forces and 6 equations
  ForceDistributor d2(robot, o);
  ForceDistributionSummary s = d2.Solve(Stance({1, 2, 3}), NominalFeet(), &f);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.status.code(), util::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.qp.status, BoxQpStatus::kNonConvex);
}

TEST(ForceDistribution, MomentsUseCorrectCrossProducts) {
  // Check A f + F_c against the definition (sum f + m g, sum r x f).
  model::RobotModel robot = Ef1();
  robot.body_p_com_m = {0.01, -0.005, 0.002};
  ForceDistributor dist(robot);
  LegVectors p = NominalFeet(), f;
  p[1].x() += 0.02;
  ForceDistributionSummary s = dist.Solve(Stance({1, 2, 3}), p, &f);
  ASSERT_TRUE(s.status.ok());
  Eigen::Vector3d F = dist.weight_N(), M = Eigen::Vector3d::Zero();
  for (int i = 1; i < 4; ++i) {
    F += f[i];
    M += (p[i] - robot.body_p_com_m).cross(f[i]);
  }
  EXPECT_NEAR((s.wrench_residual.head<3>() - F).norm(), 0.0, 1e-14);
  EXPECT_NEAR((s.wrench_residual.tail<3>() - M).norm(), 0.0, 1e-14);
}

TEST(ForceDistribution, TwoFeetOffTheCoMCannotBalanceAtAll) {
  model::RobotModel robot = Ef1();
  ForceDistributor dist(robot);
  LegVectors f;
  // Front pair only: the weight's moment about their line cannot be resisted.
  ForceDistributionSummary s = dist.Solve(Stance({0, 1}), NominalFeet(), &f);
  EXPECT_TRUE(s.converged);
  EXPECT_EQ(s.status.code(), util::StatusCode::kInfeasible);
  EXPECT_TRUE(s.balance_impossible);
  EXPECT_NE(s.status.message().find("in any way"), std::string::npos);
  // A diagonal pair through the CoM balances exactly.
  ForceDistributionSummary d = dist.Solve(Stance({1, 2}), NominalFeet(), &f);
  EXPECT_TRUE(d.status.ok()) << d.status.message();
  EXPECT_NEAR(f[1].z(), -0.487 * 9.8 / 2, 0.01);
}

// Reset() must make the next solve the cold solve of a new distributor, to the bit, also after
// solves that left bounds active and a warm start on another stance set.
TEST(ForceDistribution, ResetGivesTheColdSolveOfANewDistributor) {
  model::RobotModel robot = Ef1();
  ForceDistributionOptions o;
  o.lower_N.setConstant(-2.0);  // tight enough that some bounds are active
  o.upper_N.setConstant(2.0);
  ForceDistributor used(robot, o);
  LegVectors f_used, f_new;
  LegVectors feet = NominalFeet();
  used.Solve(Stance({1, 2, 3}), feet, &f_used);
  used.Solve(Stance({1, 2, 3}), feet, &f_used);  // warm
  used.Solve(StanceSet::All(4), feet, &f_used);
  for (const StanceSet& stance : {Stance({0, 2, 3}), StanceSet::All(4), Stance({0, 1, 3})}) {
    used.Reset();
    ForceDistributor fresh(robot, o);
    ForceDistributionSummary a = used.Solve(stance, feet, &f_used);
    ForceDistributionSummary b = fresh.Solve(stance, feet, &f_new);
    EXPECT_EQ(a.qp.iterations, b.qp.iterations);
    EXPECT_EQ(a.kkt_residual, b.kkt_residual);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(f_used[i], f_new[i]) << "leg " << i;
      for (int k = 0; k < 3; ++k) EXPECT_EQ(a.active[i][k], b.active[i][k]);
    }
  }
}
