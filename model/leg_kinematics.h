#pragma once
// Forward kinematics of one compliant leg, templated on the scalar type so
// Ceres Jets pass through, plus position Jacobians J_omega, J_q, J_qs.
// q: m active joint angles (rad). omega: 2 * links deflections (m), ordered
// per link [wx, wz]. Positions are of the foot point in the BODY frame unless
// the name says shoulder.

#include <Eigen/Core>

#include "fgc/model/robot_model.h"

namespace fgc::model {

// Maximum sizes for allocation-free workspaces.
inline constexpr int kMaxJoints = 8;
inline constexpr int kMaxLinks = 8;
inline constexpr int kMaxDeflections = 2 * kMaxLinks;
// Unknowns of one leg's statics: [omega (deflections); q (joints)].
inline constexpr int kMaxLegVariables = kMaxDeflections + kMaxJoints;

// Foot position in the shoulder frame. `q` has leg.num_joints() entries,
// `omega` has leg.num_deflections() entries (nullptr = rigid, all zero).
template <typename T>
Eigen::Matrix<T, 3, 1> ShoulderFootPosition(const LegModel& leg, BendingModel bending, const T* q,
                                            const T* omega);

// Pose of the chain's last frame (the last link's tip section, where a foot
// tag mounted rigidly on the link turns with it) in the shoulder frame.
template <typename T>
void ShoulderFootPose(const LegModel& leg, BendingModel bending, const T* q, const T* omega,
                      Eigen::Matrix<T, 3, 3>* shoulder_R_foot,
                      Eigen::Matrix<T, 3, 1>* shoulder_p_foot_m);

// Orientation of the last link's tip frame in the body frame.
template <typename T>
Eigen::Matrix<T, 3, 3> BodyFootRotation(const LegModel& leg, BendingModel bending, const T* q,
                                        const T* omega) {
  Eigen::Matrix<T, 3, 3> R;
  Eigen::Matrix<T, 3, 1> p;
  ShoulderFootPose(leg, bending, q, omega, &R, &p);
  return leg.body_R_shoulder.cast<T>() * R;
}

// Foot position in the body frame.
template <typename T>
Eigen::Matrix<T, 3, 1> BodyFootPosition(const LegModel& leg, BendingModel bending, const T* q,
                                        const T* omega) {
  Eigen::Matrix<T, 3, 1> s = ShoulderFootPosition(leg, bending, q, omega);
  return leg.body_R_shoulder.cast<T>() * s + leg.body_p_shoulder_m.cast<T>();
}

// Position Jacobians of the body-frame foot point (3 x num_deflections, 3 x
// num_joints, 3 x 3 for the passive ankle, which is identically zero because
// the ankle rotation cannot move the foot point).
struct LegJacobians {
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDeflections> J_omega;
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJoints> J_q;
  Eigen::Matrix3d J_qs;
};
// Analytic (or automatic) Jacobians at (q, omega); writes `out` without allocating.
void ComputeLegJacobians(const LegModel& leg, BendingModel bending, const double* q,
                         const double* omega, LegJacobians* out);

// First and second derivatives used by the Newton solvers of the statics.
// Variables x = [omega (num_deflections); q (num_joints)].
//   body_p_foot_m: foot in the body frame
//   J:  d foot / dx, body frame (3 x n); columns [J_omega, J_q]
//   J_rot: angular Jacobian of the last link's tip frame, body axes (3 x n):
//       a small dx turns the frame by the rotation vector J_rot dx
//   body_R_foot: orientation of that frame in the body frame
//   H:  d^2 (F . foot) / dx^2 (n x n, symmetric) for the body-axes force F, i.e. the
//       derivative of the generalized spring load J^T F with respect to x. Exact
//       (analytic, via the twists of the elementary rotations/translations of the chain).
struct LegDerivatives {
  Eigen::Vector3d body_p_foot_m = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxLegVariables> J;
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxLegVariables> J_rot;
  Eigen::Matrix3d body_R_foot = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxLegVariables, kMaxLegVariables> H;
};
// `omega` may be nullptr (rigid). `body_force_N` nullptr: H is not computed (left empty).
// Allocation-free.
void ComputeLegDerivatives(const LegModel& leg, BendingModel bending, const double* q,
                           const double* omega, const Eigen::Vector3d* body_force_N,
                           LegDerivatives* out);

namespace detail {
inline constexpr int kMaxMotions = 4 * kMaxLinks + kMaxJoints;
// The chain as elementary motions at one (q, omega), kept by the first pass of
// the two-pass form below so the Hessian pass does not redo the kinematics.
struct ChainMotions {
  // Filled field by field (no initializers: large, often on the stack), except the bool: the
  // workspace is copied when a vector of solvers grows, and copying an indeterminate bool is
  // undefined behaviour (UBSan: "load of value 39 ... for type 'bool'").
  struct Motion {
    Eigen::Vector3d axis;    // world (shoulder) axis
    Eigen::Vector3d origin;  // world origin (rotations only)
    double d1;               // f'  (never 0)
    double d2;               // f''
    int var;                 // index into x = [omega; q]
    bool rotation = false;
  };
  Motion motion[kMaxMotions];
  // Foot velocity of each motion (shoulder frame) times f_j', as structure of arrays so the
  // Hessian's dot products vectorize.
  alignas(32) double wx[kMaxMotions];
  alignas(32) double wy[kMaxMotions];
  alignas(32) double wz[kMaxMotions];
  int count = 0;
  int num_variables = 0;
};
}  // namespace detail

// Two-pass form of ComputeLegDerivatives, for Newton solvers that need H only
// at some of the points they evaluate: the first pass fills everything but H
// (left empty) and keeps the chain in `motions`; ComputeLegForceHessian then adds
// H for a force from those motions. Same values as the one-call form.
// `rotation_jacobian` false leaves J_rot empty (the statics never read it).
void ComputeLegDerivatives(const LegModel& leg, BendingModel bending, const double* q,
                           const double* omega, LegDerivatives* out, detail::ChainMotions* motions,
                           bool rotation_jacobian = true);
void ComputeLegForceHessian(const LegModel& leg, const detail::ChainMotions& motions,
                            const Eigen::Vector3d& body_force_N, LegDerivatives* out);

}  // namespace fgc::model

#include "fgc/model/leg_kinematics_impl.h"
