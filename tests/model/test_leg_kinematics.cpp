// Compliant-leg FK: Ceres Jets pass through, analytic Jacobians and Hessian
// against central differences and against forward-mode automatic differentiation.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "fgc/model/leg_kinematics.h"
#include "test_helpers.h"

namespace fgc::model {
namespace {

using testing::LoadEf1;

struct Sample {
  double q[3];
  double w[6];
};

std::vector<Sample> Samples(int n, double w_scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Sample> s(n);
  for (Sample& x : s) {
    for (double& v : x.q) v = 0.8 * u(rng);
    for (double& v : x.w) v = w_scale * u(rng);
  }
  return s;
}

TEST(LegKinematics, ZeroDeflectionIsRigid) {
  RobotModel r = LoadEf1();
  for (const LegModel& leg : r.legs)
    for (const Sample& s : Samples(10, 0.0, 1)) {
      const double zero[6] = {0, 0, 0, 0, 0, 0};
      EXPECT_EQ(ShoulderFootPosition<double>(leg, r.bending, s.q, zero),
                ShoulderFootPosition<double>(leg, r.bending, s.q, nullptr));
    }
}

// Deflection of the foot link only: at q = 0 link 3 is vertical (-z) and its
// pseudo-joint is the last element, so the foot moves by the deflection itself:
// wz perpendicular to the link, wx along the link's DH x axis, which for this
// chain is the link axis (the paper's formulation; see docs/model.md).
TEST(LegKinematics, FootLinkDeflectionMovesFootDirectly) {
  RobotModel r = LoadEf1();
  const LegModel& leg = r.legs[0];
  const double q[3] = {0, 0, 0};
  double w[6] = {0, 0, 0, 0, 0.002, -0.001};
  Eigen::Vector3d d = ShoulderFootPosition<double>(leg, r.bending, q, w) -
                      ShoulderFootPosition<double>(leg, r.bending, q, nullptr);
  EXPECT_NEAR(std::abs(d.z()), 0.002, 1e-15);     // wx: along the vertical link
  EXPECT_NEAR(d.head<2>().norm(), 0.001, 1e-15);  // wz: horizontal
}

TEST(LegKinematics, JetsPassThroughAndMatchAnalyticJacobian) {
  using Jet = ceres::Jet<double, 9>;
  RobotModel r = LoadEf1();
  for (BendingModel b : {BendingModel::kPaperAtan, BendingModel::kEulerBernoulli})
    for (const LegModel& leg : r.legs)
      for (const Sample& s : Samples(5, 0.006, 2)) {
        Jet q[3], w[6];
        for (int i = 0; i < 6; ++i) w[i] = Jet(s.w[i], i);
        for (int i = 0; i < 3; ++i) q[i] = Jet(s.q[i], 6 + i);
        Eigen::Matrix<Jet, 3, 1> p = BodyFootPosition<Jet>(leg, b, q, w);
        LegDerivatives d;
        ComputeLegDerivatives(leg, b, s.q, s.w, nullptr, &d);
        ASSERT_EQ(d.J.cols(), 9);
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(p[k].a, d.body_p_foot_m[k], 1e-15);
          for (int c = 0; c < 9; ++c) EXPECT_NEAR(p[k].v[c], d.J(k, c), 1e-13);
        }
      }
}

TEST(LegKinematics, JacobiansMatchCentralDifferences) {
  RobotModel r = LoadEf1();
  const double h = 1e-6;
  for (BendingModel b : {BendingModel::kPaperAtan, BendingModel::kEulerBernoulli})
    for (const LegModel& leg : r.legs)
      for (const Sample& s : Samples(8, 0.008, 3)) {
        LegJacobians J;
        ComputeLegJacobians(leg, b, s.q, s.w, &J);
        ASSERT_EQ(J.J_omega.cols(), 6);
        ASSERT_EQ(J.J_q.cols(), 3);
        EXPECT_EQ(J.J_qs, Eigen::Matrix3d::Zero());
        for (int i = 0; i < 9; ++i) {
          Sample plus = s, minus = s;
          double* vp = i < 6 ? &plus.w[i] : &plus.q[i - 6];
          double* vm = i < 6 ? &minus.w[i] : &minus.q[i - 6];
          *vp += h;
          *vm -= h;
          Eigen::Vector3d fd = (BodyFootPosition<double>(leg, b, plus.q, plus.w) -
                                BodyFootPosition<double>(leg, b, minus.q, minus.w)) /
                               (2 * h);
          Eigen::Vector3d an =
              i < 6 ? Eigen::Vector3d(J.J_omega.col(i)) : Eigen::Vector3d(J.J_q.col(i - 6));
          EXPECT_LT((fd - an).norm(), 1e-8) << leg.name << " var " << i;
        }
      }
}

// H = d(J^T F)/dx against central differences of the analytic J^T F.
TEST(LegKinematics, HessianOfForceWorkMatchesCentralDifferences) {
  RobotModel r = LoadEf1();
  const double h = 1e-6;
  const Eigen::Vector3d F(0.3, -0.7, -2.36);
  for (BendingModel b : {BendingModel::kPaperAtan, BendingModel::kEulerBernoulli})
    for (const LegModel& leg : r.legs)
      for (const Sample& s : Samples(6, 0.008, 4)) {
        LegDerivatives d;
        ComputeLegDerivatives(leg, b, s.q, s.w, &F, &d);
        ASSERT_EQ(d.H.rows(), 9);
        EXPECT_LT((d.H - d.H.transpose()).cwiseAbs().maxCoeff(), 1e-14);
        for (int i = 0; i < 9; ++i) {
          Sample plus = s, minus = s;
          (i < 6 ? plus.w[i] : plus.q[i - 6]) += h;
          (i < 6 ? minus.w[i] : minus.q[i - 6]) -= h;
          LegDerivatives dp, dm;
          ComputeLegDerivatives(leg, b, plus.q, plus.w, nullptr, &dp);
          ComputeLegDerivatives(leg, b, minus.q, minus.w, nullptr, &dm);
          Eigen::Matrix<double, 9, 1> fd = (dp.J.transpose() * F - dm.J.transpose() * F) / (2 * h);
          for (int k = 0; k < 9; ++k)
            EXPECT_NEAR(d.H(k, i), fd[k], 2e-7) << leg.name << " H(" << k << "," << i << ")";
        }
      }
}

}  // namespace
}  // namespace fgc::model
