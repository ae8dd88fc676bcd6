// util/units.h: the angle constants and the roll-pitch-yaw convention, against independent
// constructions (Eigen's AngleAxis products, the definition of a degree).
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "fgc/util/units.h"

namespace fgc::util {
namespace {

TEST(Units, DegreeConstants) {
  EXPECT_DOUBLE_EQ(util::kPi, std::acos(-1.0));
  EXPECT_DOUBLE_EQ(180.0 * kRadPerDeg, std::acos(-1.0));
  EXPECT_DOUBLE_EQ(std::acos(-1.0) * kDegPerRad, 180.0);
  EXPECT_NEAR(kRadPerDeg * kDegPerRad, 1.0, 1e-15);
}

// Rz(yaw) Ry(pitch) Rx(roll) built from three AngleAxis rotations.
Eigen::Matrix3d Zyx(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(Units, RotationFromRpyIsZyxAndRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> a(-3.1, 3.1), p(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d rpy(a(rng), p(rng), a(rng));
    const Eigen::Matrix3d R = RotationFromRpy<double>(rpy);
    EXPECT_LT((R - Zyx(rpy)).norm(), 1e-14) << rpy.transpose();
    EXPECT_LT((RpyFromRotation(R) - rpy).norm(), 1e-12) << rpy.transpose();
  }
  // A pure 90 deg pitch: x goes to -z (right-handed rotation about y).
  const Eigen::Matrix3d Ry = RotationFromRpy<double>(Eigen::Vector3d(0, 90 * kRadPerDeg, 0));
  EXPECT_LT((Ry * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
}

TEST(Units, RotationFromRpyPassesJets) {
  using J = ceres::Jet<double, 3>;
  const Eigen::Vector3d rpy(0.3, -0.4, 1.1);
  Eigen::Matrix<J, 3, 1> x;
  for (int k = 0; k < 3; ++k) x(k) = J(rpy(k), k);
  const Eigen::Matrix<J, 3, 3> R = RotationFromRpy<J>(x);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d up = rpy, dn = rpy;
    up(k) += h;
    dn(k) -= h;
    const Eigen::Matrix3d fd = (Zyx(up) - Zyx(dn)) / (2 * h);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(R(r, c).v(k), fd(r, c), 1e-8);
  }
}

}  // namespace
}  // namespace fgc::util
