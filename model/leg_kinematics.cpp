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
#include <cmath>

#include "fgc/model/leg_kinematics.h"
#include "fgc/util/status.h"

namespace fgc::model {
namespace {

using Motion = detail::ChainMotions::Motion;
using detail::kMaxMotions;
constexpr double kHalfPi = 1.5707963267948966;

// sin/cos of a constant chain angle; exact for 0, +-pi/2, pi (no trig call).
inline void ConstSinCos(double a, double* s, double* c) {
  if (a == 0.0) {
    *s = 0.0, *c = 1.0;
  } else if (a == kHalfPi) {
    *s = 1.0, *c = 0.0;
  } else if (a == -kHalfPi) {
    *s = -1.0, *c = 0.0;
  } else {
    *s = std::sin(a), *c = std::cos(a);
  }
}

// sin/cos of the bending rotation phi(w), without atan for the paper model:
// cos(atan u) = 1/sqrt(1+u^2), sin(atan u) = u/sqrt(1+u^2).
inline void BendSinCos(BendingModel bending, double w, double L, double sign, double* s,
                       double* c) {
  if (bending == BendingModel::kEulerBernoulli) {
    const double a = 1.5 * sign * w / L;
    *s = std::sin(a), *c = std::cos(a);
    return;
  }
  const double u = w / L;
  const double inv = 1.0 / std::sqrt(1.0 + u * u);
  *s = u * inv, *c = inv;
}

// (R) <- R * RotX / RotZ with given sin, cos.
inline void RotX(double s, double c, Eigen::Matrix3d* R) {
  for (int i = 0; i < 3; ++i) {
    const double r1 = (*R)(i, 1), r2 = (*R)(i, 2);
    (*R)(i, 1) = r1 * c + r2 * s;
    (*R)(i, 2) = r2 * c - r1 * s;
  }
}
inline void RotZ(double s, double c, Eigen::Matrix3d* R) {
  for (int i = 0; i < 3; ++i) {
    const double r0 = (*R)(i, 0), r1 = (*R)(i, 1);
    (*R)(i, 0) = r0 * c + r1 * s;
    (*R)(i, 1) = r1 * c - r0 * s;
  }
}

// phi'(w), phi''(w) of the bending rotation.
void BendDerivatives(BendingModel bending, double w, double L, double sign, double* d1,
                     double* d2) {
  if (bending == BendingModel::kEulerBernoulli) {
    *d1 = 1.5 * sign / L;
    *d2 = 0.0;
    return;
  }
  const double u = w / L;
  const double den = 1.0 + u * u;
  *d1 = 1.0 / (L * den);
  *d2 = -2.0 * u / (L * L * den * den);
}

// A kTransform (TransXYZ(xyz) Rot(rpy), precomputed; no motion) or a joint about an axis
// (Rot(axis, q)). Out of line and cold: the DH loop then compiles as without it (inlined, the
// URDF cases made the DH legs 5 % slower).
[[gnu::noinline, gnu::cold]] void GeneralStep(const GeneralElement& g, const ChainElement& e,
                                              int nw, const double* q, Eigen::Matrix3d* R,
                                              Eigen::Vector3d* p, Motion* motions, int* count) {
  if (e.type == ChainElement::Type::kTransform) {
    *p += *R * g.xyz_m;
    const Eigen::Matrix3d M = *R * g.R;
    *R = M;
    return;
  }
  Motion& m = motions[(*count)++];
  m.rotation = true;
  m.axis = *R * g.axis;
  m.origin = *p;
  m.var = nw + e.joint;
  m.d1 = 1.0;
  m.d2 = 0.0;
  const Eigen::Matrix3d M = *R * Eigen::AngleAxisd(q[e.joint], g.axis).toRotationMatrix();
  *R = M;
}

}  // namespace

void ComputeLegDerivatives(const LegModel& leg, BendingModel bending, const double* q,
                           const double* omega, LegDerivatives* out, detail::ChainMotions* chain,
                           bool rotation_jacobian) {
  const int nw = leg.num_deflections();
  const int nq = leg.num_joints();
  const int n = nw + nq;
  FGC_CHECK(nq <= kMaxJoints && leg.num_links() <= kMaxLinks, "leg too large");
  Motion* motions = chain->motion;
  int count = 0;

  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const ChainElement& e : leg.chain) {
    if (e.type == ChainElement::Type::kLinkDeflection) {
      const double L = leg.links[e.link].length_m;
      const double sgn_x = leg.links[e.link].slope_sign_x, sgn_z = leg.links[e.link].slope_sign_z;
      const int ix = 2 * e.link, iz = 2 * e.link + 1;
      const double wx = omega ? omega[ix] : 0.0;
      const double wz = omega ? omega[iz] : 0.0;
      Motion& m1 = motions[count++];  // RotX(phi(wz))
      m1.rotation = true;
      m1.axis = R.col(0);
      m1.origin = p;
      m1.var = ix + 1;
      BendDerivatives(bending, wz, L, sgn_z, &m1.d1, &m1.d2);
      double sn, cs;
      BendSinCos(bending, wz, L, sgn_z, &sn, &cs);
      RotX(sn, cs, &R);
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
      BendDerivatives(bending, wx, L, sgn_x, &m3.d1, &m3.d2);
      BendSinCos(bending, wx, L, sgn_x, &sn, &cs);
      RotZ(sn, cs, &R);
      Motion& m4 = motions[count++];  // TransZ(wz)
      m4.rotation = false;
      m4.axis = R.col(2);
      m4.var = iz;
      m4.d1 = 1.0;
      m4.d2 = 0.0;
      p += R.col(2) * wz;
      continue;
    }
    if (e.general >= 0) {  // not DH (URDF)
      GeneralStep(leg.general[e.general], e, nw, q, &R, &p, motions, &count);
      continue;
    }
    double sn, cs;
    if (e.alpha_rad != 0.0) {
      ConstSinCos(e.alpha_rad, &sn, &cs);
      RotX(sn, cs, &R);
    }
    if (e.a_m != 0.0) p += R.col(0) * e.a_m;
    if (e.type == ChainElement::Type::kJoint) {
      Motion& m = motions[count++];
      m.rotation = true;
      m.axis = R.col(2);
      m.origin = p;
      m.var = nw + e.joint;
      m.d1 = 1.0;
      m.d2 = 0.0;
      // sin/cos(q + theta) from sin/cos(q) and the (often exact) constant theta.
      double st, ct;
      ConstSinCos(e.theta_rad, &st, &ct);
      const double sq = std::sin(q[e.joint]), cq = std::cos(q[e.joint]);
      RotZ(sq * ct + cq * st, cq * ct - sq * st, &R);
    } else if (e.theta_rad != 0.0) {
      ConstSinCos(e.theta_rad, &sn, &cs);
      RotZ(sn, cs, &R);
    }
    if (e.d_m != 0.0) p += R.col(2) * e.d_m;
  }

  // Per-motion foot velocities (shoulder frame), weighted by f_j'.
  double* wx = chain->wx;
  double* wy = chain->wy;
  double* wz = chain->wz;
  chain->count = count;
  chain->num_variables = n;
  // Fixed-size accumulators (the variable count only bounds the loops below).
  Eigen::Matrix<double, 3, kMaxLegVariables> Js, Jr;
  Js.leftCols(n).setZero();
  for (int j = 0; j < count; ++j) {
    const Motion& m = motions[j];
    const Eigen::Vector3d vj = m.rotation ? Eigen::Vector3d(m.axis.cross(p - m.origin)) : m.axis;
    const Eigen::Vector3d w = m.d1 * vj;
    wx[j] = w.x(), wy[j] = w.y(), wz[j] = w.z();
    Js.col(m.var) += w;
  }
  out->body_p_foot_m = leg.body_R_shoulder * p + leg.body_p_shoulder_m;
  out->J.resize(3, n);
  for (int v = 0; v < n; ++v) out->J.col(v).noalias() = leg.body_R_shoulder * Js.col(v);
  if (rotation_jacobian) {
    Jr.leftCols(n).setZero();
    for (int j = 0; j < count; ++j)
      if (motions[j].rotation) Jr.col(motions[j].var) += motions[j].d1 * motions[j].axis;
    out->J_rot.resize(3, n);
    for (int v = 0; v < n; ++v) out->J_rot.col(v).noalias() = leg.body_R_shoulder * Jr.col(v);
  } else {
    out->J_rot.resize(3, 0);
  }
  out->body_R_foot.noalias() = leg.body_R_shoulder * R;

  out->H.resize(0, 0);
}

void ComputeLegForceHessian(const LegModel& leg, const detail::ChainMotions& chain,
                            const Eigen::Vector3d& body_force_N, LegDerivatives* out) {
  const int n = chain.num_variables, count = chain.count;
  const Motion* motions = chain.motion;
  const double *wx = chain.wx, *wy = chain.wy, *wz = chain.wz;
  const Eigen::Vector3d F = leg.body_R_shoulder.transpose() * body_force_N;
  // H = G + G^T + diag(D): G(u, v) collects the pairs j < k (each pair once, the mirror
  // comes from the transpose), D the j == k and f'' terms, so every term is added once.
  auto& H = out->H;
  H.setZero(n, n);
  double* G = H.data();  // column-major, leading dimension n
  double D[kMaxLegVariables] = {};
  alignas(32) double t[kMaxMotions];
  for (int j = 0; j < count; ++j) {
    const Motion& mj = motions[j];
    if (mj.d2 != 0.0)  // f'' term: F . v_j (v_j = w_j / f_j')
      D[mj.var] += mj.d2 / mj.d1 * (F.x() * wx[j] + F.y() * wy[j] + F.z() * wz[j]);
    if (!mj.rotation) continue;
    // F . (a_j x v_k) = (F x a_j) . v_k, times f_j' f_k'.
    const Eigen::Vector3d c = mj.d1 * F.cross(mj.axis);
    const double cx = c.x(), cy = c.y(), cz = c.z();
    for (int k = j; k < count; ++k) t[k] = cx * wx[k] + cy * wy[k] + cz * wz[k];
    const int u = mj.var;
    D[u] += t[j];
    for (int k = j + 1; k < count; ++k) G[u + motions[k].var * n] += t[k];
  }
  for (int v = 0; v < n; ++v) {
    for (int u = 0; u < v; ++u) {
      const double s = G[u + v * n] + G[v + u * n];
      G[u + v * n] = s;
      G[v + u * n] = s;
    }
    G[v + v * n] = 2.0 * G[v + v * n] + D[v];
  }
}

void ComputeLegDerivatives(const LegModel& leg, BendingModel bending, const double* q,
                           const double* omega, const Eigen::Vector3d* body_force_N,
                           LegDerivatives* out) {
  detail::ChainMotions chain;
  ComputeLegDerivatives(leg, bending, q, omega, out, &chain);
  if (body_force_N != nullptr) ComputeLegForceHessian(leg, chain, *body_force_N, out);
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
