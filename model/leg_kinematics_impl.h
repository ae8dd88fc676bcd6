#pragma once
// Template implementation of the compliant-leg forward kinematics (included by
// model/leg_kinematics.h). Works for double and ceres::Jet: the math functions
// are called unqualified after `using std::...`, so ADL finds ceres::sin etc.

#include <cmath>

#include <Eigen/Core>

#include "fgc/model/robot_model.h"

namespace fgc::model {
namespace detail {

// Tip-section rotation of a link of length L deflected by w (see BendingModel);
// slope_sign (Link::slope_sign_x/z) orients it in the euler_bernoulli model only.
template <typename T>
T BendAngle(BendingModel bending, const T& w, double length_m, double slope_sign) {
  using std::atan;
  if (bending == BendingModel::kEulerBernoulli) return w * T(1.5 * slope_sign / length_m);
  return atan(w / T(length_m));
}

// (R, p) <- (R, p) * RotX(angle): rotates columns 1 and 2 of R.
template <typename T>
void RightRotX(const T& angle, Eigen::Matrix<T, 3, 3>* R) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle);
  for (int i = 0; i < 3; ++i) {
    const T r1 = (*R)(i, 1), r2 = (*R)(i, 2);
    (*R)(i, 1) = r1 * c + r2 * s;
    (*R)(i, 2) = r2 * c - r1 * s;
  }
}

// (R, p) <- (R, p) * RotZ(angle): rotates columns 0 and 1 of R.
template <typename T>
void RightRotZ(const T& angle, Eigen::Matrix<T, 3, 3>* R) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle);
  for (int i = 0; i < 3; ++i) {
    const T r0 = (*R)(i, 0), r1 = (*R)(i, 1);
    (*R)(i, 0) = r0 * c + r1 * s;
    (*R)(i, 1) = r1 * c - r0 * s;
  }
}

// R <- R * Rot(axis, angle) for a unit axis (Rodrigues).
template <typename T>
void RightRotAxis(const Eigen::Vector3d& axis, const T& angle, Eigen::Matrix<T, 3, 3>* R) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle);
  const T v = T(1.0) - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Eigen::Matrix<T, 3, 3> A;
  A << c + v * (x * x), v * (x * y) - s * z, v * (x * z) + s * y,  //
      v * (x * y) + s * z, c + v * (y * y), v * (y * z) - s * x,   //
      v * (x * z) - s * y, v * (y * z) + s * x, c + v * (z * z);
  const Eigen::Matrix<T, 3, 3> M = *R * A;
  *R = M;
}

// A kTransform (TransXYZ(xyz) Rot(rpy), precomputed) or a joint about an axis (Rot(axis, q)).
// Out of line and cold: the DH loop of ShoulderFootPose then compiles as without it.
template <typename T>
[[gnu::noinline, gnu::cold]] void GeneralStep(const GeneralElement& g, const ChainElement& e,
                                              const T* q, Eigen::Matrix<T, 3, 3>* R,
                                              Eigen::Matrix<T, 3, 1>* p) {
  if (e.type == ChainElement::Type::kTransform) {
    *p += *R * g.xyz_m.cast<T>();
    const Eigen::Matrix<T, 3, 3> M = *R * g.R.cast<T>();
    *R = M;
  } else {
    RightRotAxis(g.axis, q[e.joint], R);
  }
}

}  // namespace detail

template <typename T>
void ShoulderFootPose(const LegModel& leg, BendingModel bending, const T* q, const T* omega,
                      Eigen::Matrix<T, 3, 3>* shoulder_R_foot,
                      Eigen::Matrix<T, 3, 1>* shoulder_p_foot_m) {
  Eigen::Matrix<T, 3, 3>& R = *shoulder_R_foot;
  Eigen::Matrix<T, 3, 1>& p = *shoulder_p_foot_m;
  R.setIdentity();
  p.setZero();
  for (const ChainElement& e : leg.chain) {
    if (e.type == ChainElement::Type::kLinkDeflection) {
      if (omega == nullptr) continue;  // rigid: identity transform
      const Link& link = leg.links[e.link];
      const double L = link.length_m;
      const T& wx = omega[2 * e.link];
      const T& wz = omega[2 * e.link + 1];
      // RotX(phi(wz)) TransX(wx) RotZ(phi(wx)) TransZ(wz)
      detail::RightRotX(detail::BendAngle(bending, wz, L, link.slope_sign_z), &R);
      p += R.col(0) * wx;
      detail::RightRotZ(detail::BendAngle(bending, wx, L, link.slope_sign_x), &R);
      p += R.col(2) * wz;
      continue;
    }
    if (e.general >= 0) {  // not DH (URDF)
      detail::GeneralStep(leg.general[e.general], e, q, &R, &p);
      continue;
    }
    // Modified DH: RotX(alpha) TransX(a) RotZ(theta + q) TransZ(d)
    if (e.alpha_rad != 0.0) detail::RightRotX(T(e.alpha_rad), &R);
    if (e.a_m != 0.0) p += R.col(0) * T(e.a_m);
    if (e.type == ChainElement::Type::kJoint) {
      detail::RightRotZ(q[e.joint] + T(e.theta_rad), &R);
    } else if (e.theta_rad != 0.0) {
      detail::RightRotZ(T(e.theta_rad), &R);
    }
    if (e.d_m != 0.0) p += R.col(2) * T(e.d_m);
  }
}

template <typename T>
Eigen::Matrix<T, 3, 1> ShoulderFootPosition(const LegModel& leg, BendingModel bending, const T* q,
                                            const T* omega) {
  Eigen::Matrix<T, 3, 3> R;
  Eigen::Matrix<T, 3, 1> p;
  ShoulderFootPose(leg, bending, q, omega, &R, &p);
  return p;
}

}  // namespace fgc::model
