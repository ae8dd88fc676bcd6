// Analytic first and second derivatives of the compliant-leg foot position.
//
// The chain is a product of elementary motions: rotations about a local x or z
// axis and translations along a local x or z axis. Each one that depends on a
// variable x_u does so through a scalar s_j = f_j(x_u) (q + theta for a joint,
// phi(w) or w for the deflection pseudo-joint). With a_j the world axis and
// o_j the world origin of motion j, and p the foot:
//   dp/ds_j = v_j = a_j x (p - o_j)   (rotation)      or  a_j   (translation)
//   d2p/ds_j ds_k = a_j x v_k  for j <= k (chain order) if j is a rotation, else 0
// (motion j moves everything after it rigidly; Jacobi identity for j < k).
// Then dp/dx_u = sum_{j in u} f_j' v_j and
//   d2(F.p)/dx_u dx_v = sum_{j in u, k in v} f_j' f_k' F.(d2p/ds_j ds_k)
//                       + delta_uv sum_{j in u} f_j'' F.v_j.
#include <array>

#include "model/leg_kinematics.h"
#include "model/util/status.h"

namespace fgc::model {
namespace {

struct Motion {
  bool rotation = false;
  Eigen::Vector3d axis;    // world (shoulder) axis
  Eigen::Vector3d origin;  // world origin (rotations only)
  int var = 0;             // index into x = [omega; q]
  double d1 = 1.0;         // f'
  double d2 = 0.0;         // f''
};

constexpr int kMaxMotions = 4 * kMaxLinks + kMaxJoints;

// phi'(w), phi''(w) of the bending rotation.
void BendDerivatives(BendingModel bending, double w, double L, double* d1, double* d2) {
  if (bending == BendingModel::kEulerBernoulli) {
    *d1 = 1.5 / L;
    *d2 = 0.0;
    return;
  }
  const double u = w / L;
  const double den = 1.0 + u * u;
  *d1 = 1.0 / (L * den);
  *d2 = -2.0 * u / (L * L * den * den);
}

}  // namespace

void ComputeLegDerivatives(const LegModel& leg, BendingModel bending, const double* q,
                           const double* omega, const Eigen::Vector3d* body_force_N,
                           LegDerivatives* out) {
  const int nw = leg.num_deflections();
  const int nq = leg.num_joints();
  const int n = nw + nq;
  FGC_CHECK(nq <= kMaxJoints && leg.num_links() <= kMaxLinks, "leg too large");
  std::array<Motion, kMaxMotions> motions;
  int count = 0;

  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const ChainElement& e : leg.chain) {
    if (e.type == ChainElement::Type::kLinkDeflection) {
      const double L = leg.links[e.link].length_m;
      const int ix = 2 * e.link, iz = 2 * e.link + 1;
      const double wx = omega ? omega[ix] : 0.0;
      const double wz = omega ? omega[iz] : 0.0;
      Motion& m1 = motions[count++];  // RotX(phi(wz))
      m1.rotation = true;
      m1.axis = R.col(0);
      m1.origin = p;
      m1.var = ix + 1;
      BendDerivatives(bending, wz, L, &m1.d1, &m1.d2);
      detail::RightRotX(detail::BendAngle(bending, wz, L), &R);
      Motion& m2 = motions[count++];  // TransX(wx)
      m2.rotation = false;
      m2.axis = R.col(0);
      m2.var = ix;
      m2.d1 = 1.0;
      m2.d2 = 0.0;
      p += R.col(0) * wx;
      Motion& m3 = motions[count++];  // RotZ(phi(wx))
      m3.rotation = true;
      m3.axis = R.col(2);
      m3.origin = p;
      m3.var = ix;
      BendDerivatives(bending, wx, L, &m3.d1, &m3.d2);
      detail::RightRotZ(detail::BendAngle(bending, wx, L), &R);
      Motion& m4 = motions[count++];  // TransZ(wz)
      m4.rotation = false;
      m4.axis = R.col(2);
      m4.var = iz;
      m4.d1 = 1.0;
      m4.d2 = 0.0;
      p += R.col(2) * wz;
      continue;
    }
    if (e.alpha_rad != 0.0) detail::RightRotX(e.alpha_rad, &R);
    if (e.a_m != 0.0) p += R.col(0) * e.a_m;
    if (e.type == ChainElement::Type::kJoint) {
      Motion& m = motions[count++];
      m.rotation = true;
      m.axis = R.col(2);
      m.origin = p;
      m.var = nw + e.joint;
      m.d1 = 1.0;
      m.d2 = 0.0;
      detail::RightRotZ(q[e.joint] + e.theta_rad, &R);
    } else if (e.theta_rad != 0.0) {
      detail::RightRotZ(e.theta_rad, &R);
    }
    if (e.d_m != 0.0) p += R.col(2) * e.d_m;
  }

  // Per-motion foot velocities (shoulder frame).
  std::array<Eigen::Vector3d, kMaxMotions> v;
  for (int j = 0; j < count; ++j)
    v[j] = motions[j].rotation ? Eigen::Vector3d(motions[j].axis.cross(p - motions[j].origin))
                               : motions[j].axis;

  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxLegVariables> Js(3, n);
  Js.setZero();
  for (int j = 0; j < count; ++j) Js.col(motions[j].var) += motions[j].d1 * v[j];
  out->body_p_foot_m = leg.body_R_shoulder * p + leg.body_p_shoulder_m;
  out->J.noalias() = leg.body_R_shoulder * Js;

  if (body_force_N == nullptr) {
    out->H.resize(0, 0);
    return;
  }
  const Eigen::Vector3d F = leg.body_R_shoulder.transpose() * (*body_force_N);
  auto& H = out->H;
  H.setZero(n, n);
  for (int j = 0; j < count; ++j) {
    const Motion& mj = motions[j];
    H(mj.var, mj.var) += mj.d2 * F.dot(v[j]);
    if (!mj.rotation) continue;
    const Eigen::Vector3d c = F.cross(mj.axis);  // F.(a x v) = (F x a).v
    for (int k = j; k < count; ++k) {
      const Motion& mk = motions[k];
      const double t = mj.d1 * mk.d1 * c.dot(v[k]);
      if (k == j) {
        H(mj.var, mj.var) += t;
      } else if (mj.var == mk.var) {
        H(mj.var, mj.var) += 2.0 * t;
      } else {
        H(mj.var, mk.var) += t;
        H(mk.var, mj.var) += t;
      }
    }
  }
}

void ComputeLegJacobians(const LegModel& leg, BendingModel bending, const double* q,
                         const double* omega, LegJacobians* out) {
  LegDerivatives d;
  ComputeLegDerivatives(leg, bending, q, omega, nullptr, &d);
  const int nw = leg.num_deflections();
  out->J_omega = d.J.leftCols(nw);
  out->J_q = d.J.middleCols(nw, leg.num_joints());
  out->J_qs.setZero();
}

}  // namespace fgc::model
