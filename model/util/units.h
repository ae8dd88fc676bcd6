#pragma once
// Angle units and roll-pitch-yaw rotations, in one place. SI inside (rad); degrees only at the
// edges (file I/O, flags, plots) through these constants. Templated on the scalar so Ceres Jets
// pass through RotationFromRpy.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace fgc::util {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRadPerDeg = kPi / 180.0;  // multiply degrees by this to get radians
inline constexpr double kDegPerRad = 180.0 / kPi;  // multiply radians by this to get degrees

// body_R_frame = Rz(yaw) Ry(pitch) Rx(roll): roll about x, then pitch about y, then yaw about z,
// all about fixed axes (the ZYX convention of robot_sag.h's rpy_rad and the experiment files).
template <typename T>
Eigen::Matrix<T, 3, 3> RotationFromRpy(const Eigen::Matrix<T, 3, 1>& rpy_rad) {
  using std::cos;
  using std::sin;
  const T cr = cos(rpy_rad(0)), sr = sin(rpy_rad(0));
  const T cp = cos(rpy_rad(1)), sp = sin(rpy_rad(1));
  const T cy = cos(rpy_rad(2)), sy = sin(rpy_rad(2));
  Eigen::Matrix<T, 3, 3> R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

// Inverse of RotationFromRpy, pitch in [-pi/2, pi/2] (clamped against rounding outside [-1, 1]);
// near pitch +-pi/2 roll and yaw are not separable and the values are whatever atan2 gives.
inline Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R) {
  return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                         std::atan2(R(1, 0), R(0, 0)));
}

}  // namespace fgc::util
