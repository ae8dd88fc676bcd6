// Rigid inverse kinematics: EF-I closed form and a generic Levenberg-Marquardt
// (damped least squares) IK with deterministic restarts.
#include "fgc/model/leg_ik.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Dense>

#include "fgc/model/leg_kinematics.h"
#include "fgc/util/options_check.h"
#include "fgc/util/units.h"

namespace fgc::model {
namespace {

double Wrap(double a) {
  a = std::remainder(a, 2.0 * util::kPi);  // [-pi, pi]
  if (a <= -util::kPi) a += 2.0 * util::kPi;
  return a;
}

std::string Vec3Text(const Eigen::Vector3d& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", v.x(), v.y(), v.z());
  return buf;
}

util::Status Unreachable(const LegModel& leg, const Eigen::Vector3d& body_p, double distance) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "leg %s: target %s m (body frame) is unreachable: %.3g m outside "
                "the rigid workspace",
                leg.name.c_str(), Vec3Text(body_p).c_str(), distance);
  return {util::StatusCode::kUnreachable, buf};
}

using VecQ = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;

void ClampToLimits(const LegModel& leg, VecQ* q) {
  for (int i = 0; i < leg.num_joints(); ++i)
    (*q)[i] = std::clamp((*q)[i], leg.joints[i].lower_rad, leg.joints[i].upper_rad);
}

bool WithinLimits(const LegModel& leg, const double* q) {
  for (int i = 0; i < leg.num_joints(); ++i)
    if (q[i] < leg.joints[i].lower_rad || q[i] > leg.joints[i].upper_rad) return false;
  return true;
}

// One LM run from q. Returns the final residual norm.
double RunLm(const LegModel& leg, BendingModel bending, const Eigen::Vector3d& target,
             const IkOptions& options, VecQ* q, int* iterations) {
  LegDerivatives d;
  ComputeLegDerivatives(leg, bending, q->data(), nullptr, nullptr, &d);
  Eigen::Vector3d e = target - d.body_p_foot_m;
  double err = e.norm();
  double lambda = 1e-3;  // damping (m)
  for (int it = 0; it < options.max_iterations; ++it) {
    if (err < options.tolerance_m) break;
    ++*iterations;
    const auto J = d.J.middleCols(leg.num_deflections(), leg.num_joints());  // J_q
    const Eigen::Matrix3d JJt = J * J.transpose();
    bool improved = false;
    for (int tries = 0; tries < 12; ++tries) {
      Eigen::Matrix3d A = JJt;
      A.diagonal().array() += lambda * lambda;
      VecQ dq = J.transpose() * A.ldlt().solve(e);
      VecQ qn = *q + dq;
      ClampToLimits(leg, &qn);
      LegDerivatives dn;
      ComputeLegDerivatives(leg, bending, qn.data(), nullptr, nullptr, &dn);
      const Eigen::Vector3d en = target - dn.body_p_foot_m;
      const double errn = en.norm();
      if (std::isfinite(errn) && errn < err) {
        const double step = (qn - *q).norm();
        const bool stalled = err - errn < 1e-15;  // at a minimum of |e| (outside the workspace)
        *q = qn;
        d = dn;
        e = en;
        err = errn;
        lambda = std::max(lambda * 0.2, 1e-12);
        improved = true;
        if (step < 1e-16 || stalled) return err;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;  // local minimum of |e| (target outside the workspace)
  }
  return err;
}

}  // namespace

std::string IkSummary::BriefReport() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "rigid IK (%s): %s, %d iterations, residual %.3g m",
                closed_form ? "closed form" : "numeric", converged ? "converged" : "FAILED",
                iterations, residual_m);
  return buf;
}

namespace detail {

util::Status ClosedFormIkShoulder(const LegModel& leg, const Eigen::Vector3d& s, double q[3]) {
  const ClosedFormIk& c = leg.closed_form_ik;
  FGC_CHECK(c.valid && leg.num_joints() == 3 && leg.num_links() >= 3,
            "closed-form IK needs 3 joints, 3 links and a sign set");
  const double L1 = leg.links[0].length_m, L2 = leg.links[1].length_m, L3 = leg.links[2].length_m;
  const double x = s.x(), y = s.y(), z = s.z();
  const double yz = std::sqrt(y * y + z * z);
  const double r = s.norm();
  const double sum = L1 * L1 + L2 * L2 + L3 * L3;
  const double r_min = std::sqrt(std::max(0.0, sum - 2 * L1 * L2));
  const double r_max = std::sqrt(sum + 2 * L1 * L2);
  const double kTol = 1e-12;
  if (!std::isfinite(r)) return {util::StatusCode::kInvalidArgument, "target is not finite"};
  double distance = 0.0;
  if (yz < L3 - kTol) distance = std::max(distance, L3 - yz);
  if (r > r_max + kTol) distance = std::max(distance, r - r_max);
  if (r < r_min - kTol) distance = std::max(distance, r_min - r);
  if (distance > 0.0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", distance);
    return {util::StatusCode::kUnreachable, buf};
  }
  const double yz2 = std::max(0.0, y * y + z * z - L3 * L3);
  q[0] = std::atan2(c.fz * z, c.fy * y) + c.f1 * std::atan2(L3, std::sqrt(yz2));
  const double arg = std::clamp((sum - r * r) / (2 * L1 * L2), -1.0, 1.0);
  q[2] = c.f2 * std::asin(arg);
  const double s3 = std::sin(q[2]), c3 = std::cos(q[2]);
  const double a = L1 + c.f0 * L2 * s3, b = L2 * c3;
  const double w = std::max(0.0, a * a + b * b - x * x);
  q[1] = std::atan2(c.fx * x, std::sqrt(w)) + c.f0 * std::atan2(b, a);
  for (int i = 0; i < 3; ++i) q[i] = Wrap(q[i]);
  return util::Status::Ok();
}

}  // namespace detail

util::Status IkOptions::Validate() const {
  return util::OptionsCheck()
      .Positive("tolerance_m", tolerance_m, "m")
      .AtLeast("max_iterations", max_iterations, 1);
}

util::Status SolveRigidIk(const LegModel& leg, const Eigen::Vector3d& body_p_foot_m,
                          const IkOptions& options, Eigen::VectorXd* q, IkSummary* summary) {
  FGC_CHECK(q != nullptr, "q is null");
  FGC_RETURN_IF_ERROR(options.Validate());
  const int nq = leg.num_joints();
  IkSummary local;
  IkSummary& sum = summary ? *summary : local;
  sum = IkSummary();
  if (!body_p_foot_m.allFinite())
    return util::InvalidArgument("leg " + leg.name + ": target is not finite");
  // Rigid IK ignores the bending model (all deflections zero).
  const BendingModel bending = BendingModel::kPaperAtan;

  if (options.prefer_closed_form && leg.closed_form_ik.valid) {
    const Eigen::Vector3d s =
        leg.body_R_shoulder.transpose() * (body_p_foot_m - leg.body_p_shoulder_m);
    double qc[3];
    util::Status st = detail::ClosedFormIkShoulder(leg, s, qc);
    if (st.code() == util::StatusCode::kUnreachable) {
      sum.closed_form = true;
      sum.residual_m = std::stod(st.message());
      return Unreachable(leg, body_p_foot_m, sum.residual_m);
    }
    if (st.ok() && WithinLimits(leg, qc)) {
      const Eigen::Vector3d p = BodyFootPosition<double>(leg, bending, qc, nullptr);
      const double res = (p - body_p_foot_m).norm();
      if (res < 1e-9) {
        q->resize(nq);
        for (int i = 0; i < 3; ++i) (*q)[i] = qc[i];
        sum.converged = true;
        sum.closed_form = true;
        sum.residual_m = res;
        return util::Status::Ok();
      }
    }
    // Outside the joint limits or not an exact inverse: fall through to numeric IK.
  }

  // Seeds: the caller's guess, the nominal angles, then deterministic spreads.
  VecQ nominal(nq);
  for (int i = 0; i < nq; ++i)
    nominal[i] = leg.q_nominal_rad.size() == nq ? leg.q_nominal_rad[i] : 0.0;
  VecQ best(nq);
  double best_err = std::numeric_limits<double>::infinity();
  const int kSeeds = 10;
  unsigned lcg = 12345u;
  for (int seed = 0; seed < kSeeds; ++seed) {
    VecQ qs(nq);
    if (seed == 0) {
      if (q->size() != nq || !q->allFinite()) continue;
      for (int i = 0; i < nq; ++i) qs[i] = (*q)[i];
    } else if (seed == 1) {
      qs = nominal;
    } else {
      for (int i = 0; i < nq; ++i) {
        lcg = lcg * 1664525u + 1013904223u;
        const double u = (lcg >> 8) * (1.0 / 16777216.0);  // [0, 1)
        qs[i] = nominal[i] + (2.0 * u - 1.0) * 0.4 * seed;
      }
    }
    ClampToLimits(leg, &qs);
    const double err = RunLm(leg, bending, body_p_foot_m, options, &qs, &sum.iterations);
    if (err < best_err) {
      best_err = err;
      best = qs;
    }
    if (best_err < options.tolerance_m) break;
  }
  sum.residual_m = best_err;
  if (best_err < options.tolerance_m) {
    q->resize(nq);
    for (int i = 0; i < nq; ++i) (*q)[i] = best[i];
    sum.converged = true;
    return util::Status::Ok();
  }
  // The LM minimum of |p(q) - target| is the distance to the workspace.
  if (best_err > 1e-7) return Unreachable(leg, body_p_foot_m, best_err);
  char buf[200];
  std::snprintf(buf, sizeof buf, "leg %s: numeric IK did not converge (residual %.3g m > %.3g m)",
                leg.name.c_str(), best_err, options.tolerance_m);
  return {util::StatusCode::kNoConvergence, buf};
}

}  // namespace fgc::model
