// Compliant statics of one leg: Newton's method with the exact Jacobian.
//
// Unknowns y = [omega (nw); q_actual (nq); F (3, SolveFootForce only)].
// Residual rows, in compliance form so that infinite stiffness is exact:
//   position (inverse, foot force):  foot(omega, q_actual) - target          (3, m)
//   link springs:                    omega_i - c_i (J^T F)_i                 (nw, m)
//   joint springs (forward, foot force): q_j - q_cmd_j - c_j (J^T F)_j      (nq, rad)
// with c = 1/k. The inverse problem eliminates q_cmd (it follows from the joint
// springs afterwards), leaving 3 + nw equations in nw + nq unknowns: square for
// 3 joints (EF-I); otherwise the step is the least-squares / minimum-norm one.
// d(J^T F)/dy is the Hessian H of F . foot (ComputeLegDerivatives) plus J^T for
// the force columns.
#include "fgc/model/leg_statics.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>

#include "fgc/model/leg_ik.h"
#include "fgc/util/options_check.h"

namespace fgc::model {
namespace {

// Small dense solver: Gaussian elimination with partial pivoting on the
// row-major augmented matrix [A | B] (contiguous rows: the compiler vectorizes
// the row operations; for the EF-I sizes n = 9, 12 the size is a compile-time
// constant). About 3x fewer instructions than Eigen's dynamic-size LU here.
// A is column-major with leading dimension n (Eigen layout); B has nrhs columns
// (column-major, leading dimension n) and is overwritten with the solution.
// Returns false for a (numerically) singular A.
template <int kN, int kRhs>  // > 0: compile-time size / number of right-hand sides; 0: runtime
bool GaussSolveT(const double* A, int n_runtime, double* B, int nrhs_runtime) {
  const int n = kN > 0 ? kN : n_runtime;
  const int nrhs = kRhs > 0 ? kRhs : nrhs_runtime;
  constexpr int kRows = kN > 0 ? kN : detail::kMaxStaticsUnknowns;
  constexpr int kMaxCols = kN > 0 && kRhs > 0 ? kN + kRhs : detail::kMaxStaticsUnknowns + 3;
  const int cols = n + nrhs;
  double m[kRows][kMaxCols];
  double scale = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      m[i][j] = A[i + j * n];
      scale = std::max(scale, std::abs(m[i][j]));
    }
    for (int r = 0; r < nrhs; ++r) m[i][n + r] = B[i + r * n];
  }
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  for (int k = 0; k < n; ++k) {
    int p = k;
    double best = std::abs(m[k][k]);
    for (int i = k + 1; i < n; ++i)
      if (std::abs(m[i][k]) > best) best = std::abs(m[i][k]), p = i;
    if (best <= 1e-14 * scale) return false;
    if (p != k)
      for (int j = k; j < cols; ++j) std::swap(m[k][j], m[p][j]);
    const double inv = 1.0 / m[k][k];
    for (int i = k + 1; i < n; ++i) {
      const double f = m[i][k] * inv;
      if (f == 0.0) continue;
      for (int j = k + 1; j < cols; ++j) m[i][j] -= f * m[k][j];
    }
  }
  for (int r = 0; r < nrhs; ++r)
    for (int k = n - 1; k >= 0; --k) {
      double v = m[k][n + r];
      for (int j = k + 1; j < n; ++j) v -= m[k][j] * B[j + r * n];
      B[k + r * n] = v / m[k][k];
    }
  return true;
}

// EF-I sizes: 9 (inverse, forward: 6 deflections + 3 joints), 12 (foot force); one
// right-hand side (Newton step) or three (d force / d foot).
bool GaussSolve(const double* A, int n, double* B, int nrhs) {
  if (n == 9 && nrhs == 1) return GaussSolveT<9, 1>(A, 9, B, 1);
  if (n == 12 && nrhs == 1) return GaussSolveT<12, 1>(A, 12, B, 1);
  if (n == 12 && nrhs == 3) return GaussSolveT<12, 3>(A, 12, B, 3);
  return GaussSolveT<0, 0>(A, n, B, nrhs);
}

// Newton step of the square inverse statics (3 joints) by block elimination, for
// compile-time sizes. Unknowns [dw (kNw); dq (kNq)]; rows
//   springs  (I - C H_ww) dw - C H_wq dq = -r_s   (kNw rows, B = I - C H_ww)
//   position J_w dw + J_q dq            = -r_p   (3 rows)
// B is close to the identity (C H_ww is the load's geometric stiffness over the
// link stiffness) and needs no pivoting: eliminating it leaves the 3x3 Schur
// complement S = J_q - J_w B^-1 C' (C' = -C H_wq), solved with partial pivoting.
// About 3x faster than the pivoted elimination of the whole matrix, same step to
// rounding. Returns false (caller falls back to GaussSolve) on a small pivot or
// a large multiplier in B, or a singular S.
// H: n x n column-major (n = kNw + kNq, symmetric); J: 3 x n column-major;
// c: compliances [w; q]; r: residual [r_p (3); r_s (kNw)]; dy: the step.
template <int kNw, int kNq>
bool InverseStepBlock(const double* H, const double* J, const double* c, const double* r,
                      double* dy) {
  static_assert(kNq == 3, "square only for 3 joints");
  constexpr int n = kNw + kNq;
  constexpr int kCols = kNq + 1;  // right-hand sides: the kNq columns of C', then -r_s
  double B[kNw][kNw];
  double X[kNw][kCols];
  for (int i = 0; i < kNw; ++i) {
    // Row i of H is its column i (symmetric, contiguous).
    const double* h = H + i * n;
    for (int j = 0; j < kNw; ++j) B[i][j] = -c[i] * h[j];
    B[i][i] += 1.0;
    for (int j = 0; j < kNq; ++j) X[i][j] = -c[i] * h[kNw + j];
    X[i][kNq] = -r[3 + i];
  }
  // Forward elimination without pivoting (multipliers bounded: see above).
  for (int k = 0; k < kNw; ++k) {
    const double piv = B[k][k];
    if (!(std::abs(piv) > 1e-8)) return false;
    const double inv = 1.0 / piv;
    for (int i = k + 1; i < kNw; ++i) {
      const double f = B[i][k] * inv;
      if (!(std::abs(f) <= 100.0)) return false;
      for (int j = k + 1; j < kNw; ++j) B[i][j] -= f * B[k][j];
      for (int j = 0; j < kCols; ++j) X[i][j] -= f * X[k][j];
    }
  }
  for (int k = kNw - 1; k >= 0; --k) {
    const double inv = 1.0 / B[k][k];
    for (int j = 0; j < kCols; ++j) {
      double v = X[k][j];
      for (int m = k + 1; m < kNw; ++m) v -= B[k][m] * X[m][j];
      X[k][j] = v * inv;
    }
  }
  // Schur complement [S | t] = [J_q | -r_p] - J_w X.
  double S[3][4];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < kNq; ++j) S[i][j] = J[i + 3 * (kNw + j)];
    S[i][3] = -r[i];
    for (int m = 0; m < kNw; ++m) {
      const double jw = J[i + 3 * m];
      for (int j = 0; j < kCols; ++j) S[i][j] -= jw * X[m][j];
    }
  }
  double scale = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) scale = std::max(scale, std::abs(S[i][j]));
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  for (int k = 0; k < 3; ++k) {
    int p = k;
    for (int i = k + 1; i < 3; ++i)
      if (std::abs(S[i][k]) > std::abs(S[p][k])) p = i;
    if (!(std::abs(S[p][k]) > 1e-14 * scale)) return false;
    if (p != k)
      for (int j = k; j < 4; ++j) std::swap(S[k][j], S[p][j]);
    const double inv = 1.0 / S[k][k];
    for (int i = k + 1; i < 3; ++i) {
      const double f = S[i][k] * inv;
      for (int j = k + 1; j < 4; ++j) S[i][j] -= f * S[k][j];
    }
  }
  double dq[3];
  for (int k = 2; k >= 0; --k) {
    double v = S[k][3];
    for (int j = k + 1; j < 3; ++j) v -= S[k][j] * dq[j];
    dq[k] = v / S[k][k];
  }
  // Back to the deflections: dw = B^-1 (-r_s) - (B^-1 C') dq, both held in X.
  for (int i = 0; i < kNw; ++i) {
    double v = X[i][kNq];
    for (int j = 0; j < kNq; ++j) v -= X[i][j] * dq[j];
    dy[i] = v;
  }
  for (int j = 0; j < kNq; ++j) dy[kNw + j] = dq[j];
  return true;
}

}  // namespace

std::string LegStaticsSummary::BriefReport() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "leg statics: %s, %d iterations, position residual %.3g m, balance residual %.3g",
                converged ? "converged" : "FAILED", iterations, residual_m, balance_residual);
  std::string s = buf;
  if (!status.ok()) s += " (" + status.ToString() + ")";
  return s;
}

util::Status LegStaticsOptions::Validate() const {
  return util::OptionsCheck()
      .Positive("tolerance_m", tolerance_m, "m")
      .Positive("tolerance_N", tolerance_N, "N")
      .AtLeast("max_iterations", max_iterations, 1)
      .PositiveOrInf("max_deflection_ratio", max_deflection_ratio);
}

LegStaticsSolver::LegStaticsSolver(const RobotModel& robot, int leg_index,
                                   LegStaticsOptions options)
    : robot_(&robot), leg_index_(leg_index), options_(options) {
  const util::Status valid = options_.Validate();
  FGC_CHECK(valid.ok(), "LegStaticsOptions: " + valid.message());
  FGC_CHECK(leg_index >= 0 && leg_index < robot.num_legs(),
            "leg index " + std::to_string(leg_index) + " out of range");
  leg_ = &robot.legs[leg_index];
  const int nw = leg_->num_deflections(), nq = leg_->num_joints();
  FGC_CHECK(nq <= kMaxJoints && leg_->num_links() <= kMaxLinks, "leg too large");
  compliance_.resize(nw + nq);
  for (int l = 0; l < leg_->num_links(); ++l) {
    compliance_[2 * l] = 1.0 / leg_->links[l].k_x_N_per_m;  // 1/inf = 0
    compliance_[2 * l + 1] = 1.0 / leg_->links[l].k_z_N_per_m;
  }
  for (int j = 0; j < nq; ++j) compliance_[nw + j] = 1.0 / leg_->joints[j].stiffness_Nm_per_rad;
  length_scale_m_ = 0.0;
  for (const Link& l : leg_->links) length_scale_m_ += l.length_m;
  if (!(length_scale_m_ > 0)) length_scale_m_ = 0.1;
}

double LegStaticsSolver::Evaluate(Mode mode, const detail::StaticsVector& y,
                                  const Eigen::Vector3d& body_p_foot_m,
                                  const Eigen::Vector3d& force_N, const double* q_cmd) {
  const int nw = leg_->num_deflections(), nq = leg_->num_joints(), n = nw + nq;
  const bool has_pos = mode != Mode::kForward;
  const bool has_joint_rows = mode != Mode::kInverse;
  const bool has_force = mode == Mode::kFootForce;
  const Eigen::Vector3d F = has_force ? Eigen::Vector3d(y.segment<3>(n)) : force_N;
  ws_.force_N = F;
  auto& d = ws_.deriv;
  // First pass only (no H): most evaluations are line-search trials or the
  // converged point, which need the residual alone; Linearize() adds H.
  ComputeLegDerivatives(*leg_, robot_->bending, y.data() + nw, y.data(), &d, &ws_.motions,
                        /*rotation_jacobian=*/false);
  const int rows = (has_pos ? 3 : 0) + nw + (has_joint_rows ? nq : 0);
  auto& r = ws_.r;
  r.resize(rows);
  double merit = 0.0;
  int row = 0;
  if (has_pos) {
    r.head<3>() = d.body_p_foot_m - body_p_foot_m;
    merit += r.head<3>().squaredNorm();
    row = 3;
  }
  const int nv = has_joint_rows ? n : nw;  // variables with a spring row
  for (int i = 0; i < nv; ++i, ++row) {
    const double c = compliance_[i];
    const double g = d.J.col(i).dot(F);  // (J^T F)_i
    if (i < nw) {
      r[row] = y[i] - c * g;
      merit += r[row] * r[row];
    } else {
      r[row] = y[i] - q_cmd[i - nw] - c * g;
      merit += (length_scale_m_ * r[row]) * (length_scale_m_ * r[row]);
    }
  }
  return merit;
}

void LegStaticsSolver::Linearize(Mode mode, bool hessian_ready) {
  const int nw = leg_->num_deflections(), nq = leg_->num_joints(), n = nw + nq;
  const bool has_pos = mode != Mode::kForward;
  const bool has_joint_rows = mode != Mode::kInverse;
  const bool has_force = mode == Mode::kFootForce;
  auto& d = ws_.deriv;
  if (!hessian_ready) ComputeLegForceHessian(*leg_, ws_.motions, ws_.force_N, &d);
  const int rows = (has_pos ? 3 : 0) + nw + (has_joint_rows ? nq : 0);
  const int cols = n + (has_force ? 3 : 0);
  auto& A = ws_.A;
  A.setZero(rows, cols);
  int row = 0;
  if (has_pos) {
    A.topLeftCorner(3, n) = d.J;
    row = 3;
  }
  const int nv = has_joint_rows ? n : nw;
  for (int i = 0; i < nv; ++i, ++row) {
    const double c = compliance_[i];
    if (c != 0.0) {
      A.row(row).head(n) = -c * d.H.row(i);
      if (has_force) A.block<1, 3>(row, n) = -c * d.J.col(i).transpose();
    }
    A(row, i) += 1.0;
  }
}

bool LegStaticsSolver::Newton(Mode mode, const Eigen::Vector3d& body_p_foot_m,
                              const Eigen::Vector3d& force_N, const double* q_cmd,
                              LegStaticsSummary* sum) {
  const int nw = leg_->num_deflections(), nq = leg_->num_joints(), n = nw + nq;
  const bool has_pos = mode != Mode::kForward;
  const bool has_joint_rows = mode != Mode::kInverse;
  auto& y = ws_.y;
  auto& dy = ws_.dy;
  auto& yt = ws_.y_trial;
  // Rigid directions: exactly zero deflection / command angle, every step.
  auto pin = [&](detail::StaticsVector* v) {
    for (int i = 0; i < n; ++i)
      if (compliance_[i] == 0.0) {
        if (i < nw)
          (*v)[i] = 0.0;
        else if (has_joint_rows)
          (*v)[i] = q_cmd[i - nw];
      }
  };
  pin(&y);
  double merit = Evaluate(mode, y, body_p_foot_m, force_N, q_cmd);
  sum->converged = false;
  sum->iterations = 0;
  for (int it = 0;; ++it) {
    if (!std::isfinite(merit)) return false;
    // Residuals in physical units.
    const auto& r = ws_.r;
    const int spring0 = has_pos ? 3 : 0;
    double balance = 0.0;
    const int nv = has_joint_rows ? n : nw;
    for (int i = 0; i < nv; ++i) {
      const double c = compliance_[i];
      if (c != 0.0) balance = std::max(balance, std::abs(r[spring0 + i]) / c);
    }
    sum->balance_residual = balance;
    if (has_pos) sum->residual_m = r.head<3>().norm();
    // The inverse statics' test needs only the residual: a converged point is not
    // linearised. (The foot-force mode goes on: its d r / d y gives dforce_dfoot.)
    if (mode == Mode::kInverse && sum->residual_m < options_.tolerance_m &&
        balance < options_.tolerance_N) {
      sum->converged = true;
      return true;
    }

    // Newton step. EF-I's inverse statics (6 deflections, 3 joints) by block
    // elimination straight from H and J; the general matrix otherwise or when that
    // declines (small pivot).
    bool stepped = false;
    if (mode == Mode::kInverse && nw == 6 && nq == 3) {
      ComputeLegForceHessian(*leg_, ws_.motions, ws_.force_N, &ws_.deriv);
      dy.resize(n);
      stepped = InverseStepBlock<6, 3>(ws_.deriv.H.data(), ws_.deriv.J.data(), compliance_.data(),
                                       r.data(), dy.data());
      if (!stepped) Linearize(mode, /*hessian_ready=*/true);
    } else {
      Linearize(mode);
    }
    const auto& A = ws_.A;
    if (stepped) {
      // dy holds the step.
    } else if (A.rows() == A.cols()) {
      dy = -r;
      if (!GaussSolve(A.data(), static_cast<int>(A.rows()), dy.data(), 1))
        return false;                  // singular (e.g. a rigid leg asked for a foot force)
    } else if (A.rows() > A.cols()) {  // over-determined (fewer than 3 joints)
      detail::StaticsMatrix N = A.transpose() * A;
      N.diagonal().array() += 1e-14 * (1.0 + N.diagonal().maxCoeff());
      dy = N.ldlt().solve(-(A.transpose() * r));
    } else {  // redundant leg: minimum-norm step
      detail::StaticsMatrix N = A * A.transpose();
      N.diagonal().array() += 1e-14 * (1.0 + N.diagonal().maxCoeff());
      dy = A.transpose() * N.ldlt().solve(-r);
    }
    if (!dy.allFinite()) return false;
    if (!has_pos) {
      // Forward statics: first-order foot error of the remaining residual.
      sum->residual_m = (ws_.deriv.J * dy.head(n)).norm();
    }
    if (sum->residual_m < options_.tolerance_m && balance < options_.tolerance_N) {
      sum->converged = true;
      if (has_pos) return true;
      // Forward: take the (tiny) final step too, so the state is at least as good.
      yt = y + dy;
      pin(&yt);
      const double m = Evaluate(mode, yt, body_p_foot_m, force_N, q_cmd);
      if (std::isfinite(m) && m <= merit)
        y = yt;
      else
        Evaluate(mode, y, body_p_foot_m, force_N, q_cmd);
      return true;
    }
    if (it >= options_.max_iterations) return false;
    // Backtracking line search on the scaled residual norm.
    double alpha = 1.0;
    bool accepted = false;
    for (int k = 0; k < 30; ++k, alpha *= 0.5) {
      yt = y + alpha * dy;
      pin(&yt);
      const double m = Evaluate(mode, yt, body_p_foot_m, force_N, q_cmd);
      if (std::isfinite(m) && m < merit * (1.0 - 1e-4 * alpha)) {
        y = yt;
        merit = m;
        accepted = true;
        break;
      }
    }
    ++sum->iterations;
    if (!accepted) {
      // No decrease (converged to rounding level or a singular point): re-evaluate at y.
      merit = Evaluate(mode, y, body_p_foot_m, force_N, q_cmd);
      const auto& r2 = ws_.r;
      double b2 = 0.0;
      for (int i = 0; i < nv; ++i)
        if (compliance_[i] != 0.0) b2 = std::max(b2, std::abs(r2[spring0 + i]) / compliance_[i]);
      sum->balance_residual = b2;
      if (has_pos) sum->residual_m = r2.head<3>().norm();
      sum->converged =
          has_pos && sum->residual_m < options_.tolerance_m && b2 < options_.tolerance_N;
      if (sum->converged && mode == Mode::kFootForce) Linearize(mode);  // for dforce_dfoot
      return sum->converged;
    }
  }
}

LegStaticsSummary LegStaticsSolver::Solve(Mode mode, const Eigen::Vector3d& body_p_foot_m,
                                          const Eigen::Vector3d& force_N, const double* q_cmd,
                                          LegState* state) {
  FGC_CHECK(state != nullptr, "state is null");
  const int nw = leg_->num_deflections(), nq = leg_->num_joints(), n = nw + nq;
  const bool has_force = mode == Mode::kFootForce;
  LegStaticsSummary sum;
  if (!body_p_foot_m.allFinite() || !force_N.allFinite() ||
      (q_cmd && !Eigen::Map<const Eigen::VectorXd>(q_cmd, nq).allFinite())) {
    sum.status = util::InvalidArgument("leg " + leg_->name + ": non-finite input to the statics");
    sum.residual_m = std::numeric_limits<double>::infinity();
    return sum;
  }
  auto& y = ws_.y;
  y.resize(n + (has_force ? 3 : 0));
  util::Status ik_status;
  const bool warm = state->deflection_m.size() == nw && state->q_actual_rad.size() == nq &&
                    state->deflection_m.allFinite() && state->q_actual_rad.allFinite() &&
                    (!has_force || state->force_N.allFinite());
  auto cold_start = [&]() {
    y.head(nw).setZero();
    if (mode == Mode::kInverse) {
      // Rigid IK of the target (the closed form directly: no allocation). The loader
      // checked that the sign set inverts the chain; Newton checks the result anyway.
      bool done = false;
      if (leg_->closed_form_ik.valid) {
        const Eigen::Vector3d s =
            leg_->body_R_shoulder.transpose() * (body_p_foot_m - leg_->body_p_shoulder_m);
        double qc[3];
        if (detail::ClosedFormIkShoulder(*leg_, s, qc).ok()) {
          for (int j = 0; j < 3; ++j) y[nw + j] = qc[j];
          done = true;
          // Predictor: deflect the rigid pose under F (omega = C J_w^T F), then re-aim the
          // rigid IK at the target shifted back by that deflection (exact FK: the first-order
          // J_w omega is too crude here). Saves about one Newton iteration.
          ComputeLegDerivatives(*leg_, robot_->bending, qc, nullptr, &ws_.deriv, &ws_.motions,
                                /*rotation_jacobian=*/false);
          for (int i = 0; i < nw; ++i) y[i] = compliance_[i] * ws_.deriv.J.col(i).dot(force_N);
          ComputeLegDerivatives(*leg_, robot_->bending, qc, y.data(), &ws_.deriv, &ws_.motions,
                                /*rotation_jacobian=*/false);
          const Eigen::Vector3d d = ws_.deriv.body_p_foot_m - body_p_foot_m;
          double qp[3];
          if (y.head(nw).allFinite() &&
              detail::ClosedFormIkShoulder(*leg_, s - leg_->body_R_shoulder.transpose() * d, qp)
                  .ok()) {
            for (int j = 0; j < 3; ++j) y[nw + j] = qp[j];
          } else {
            y.head(nw).setZero();
          }
        }
      }
      if (!done) {
        Eigen::VectorXd q = state->q_actual_rad.size() == nq ? Eigen::VectorXd(state->q_actual_rad)
                                                             : leg_->q_nominal_rad;
        if (q.size() != nq || !q.allFinite()) q = Eigen::VectorXd::Zero(nq);
        ik_status = SolveRigidIk(*leg_, body_p_foot_m, IkOptions{}, &q);
        y.segment(nw, nq) = q;
      }
    } else {
      for (int j = 0; j < nq; ++j) y[nw + j] = q_cmd[j];
    }
    if (has_force) y.tail<3>().setZero();
  };
  bool ok = false;
  if (warm) {
    y.head(nw) = state->deflection_m;
    y.segment(nw, nq) = state->q_actual_rad;
    if (has_force) y.tail<3>() = state->force_N;
    ok = Newton(mode, body_p_foot_m, force_N, q_cmd, &sum);
  }
  if (!ok) {
    const int warm_iterations = sum.iterations;
    cold_start();
    ok = Newton(mode, body_p_foot_m, force_N, q_cmd, &sum);
    sum.iterations += warm_iterations;
  }
  if (!y.allFinite()) {  // never hand out NaN: fall back to the cold start point
    cold_start();
    Evaluate(mode, y, body_p_foot_m, force_N, q_cmd);
    ok = false;
  }

  // Fill the state from y (ws_.deriv was evaluated at y).
  const Eigen::Vector3d F = has_force ? Eigen::Vector3d(y.tail<3>()) : force_N;
  state->deflection_m = y.head(nw);
  state->q_actual_rad = y.segment(nw, nq);
  state->force_N = F;
  state->body_p_foot_m = ws_.deriv.body_p_foot_m;
  state->q_cmd_rad.resize(nq);
  for (int j = 0; j < nq; ++j) {
    if (mode == Mode::kInverse)
      state->q_cmd_rad[j] = y[nw + j] - compliance_[nw + j] * ws_.deriv.J.col(nw + j).dot(F);
    else
      state->q_cmd_rad[j] = q_cmd[j];
  }
  if (mode == Mode::kInverse) {
    // Joint-spring balance holds by construction of q_cmd; include it for completeness.
    for (int j = 0; j < nq; ++j) {
      const double c = compliance_[nw + j];
      if (c == 0.0) continue;
      const double b = std::abs((state->q_actual_rad[j] - state->q_cmd_rad[j]) / c -
                                ws_.deriv.J.col(nw + j).dot(F));
      sum.balance_residual = std::max(sum.balance_residual, b);
    }
  }
  if (ok && has_force) {
    // dF/dp: A dy = [I3; 0] dp for the position rows (r_pos = foot - p).
    const int m = n + 3;
    ws_.lu.setZero(m, 3);  // right-hand sides [I3; 0], then the solution
    ws_.lu.topRows<3>().setIdentity();
    if (GaussSolve(ws_.A.data(), m, ws_.lu.data(), 3)) ws_.dforce_dfoot = ws_.lu.bottomRows<3>();
  }
  if (ok) {
    // A converged equilibrium outside the model's validity is not a result:
    // soft joints turned past their limits, links bent beyond small deflections.
    char buf[240];
    for (int j = 0; j < nq && sum.valid; ++j) {
      const Joint& jt = leg_->joints[j];
      const double tol = 1e-9;
      for (const double q : {state->q_cmd_rad[j], state->q_actual_rad[j]}) {
        if (q >= jt.lower_rad - tol && q <= jt.upper_rad + tol) continue;
        std::snprintf(buf, sizeof buf,
                      "leg %s: joint %s: %s angle %.4g rad outside its limits [%.4g, %.4g] rad "
                      "(joints[].lower_rad/upper_rad of the robot file): not a physical "
                      "equilibrium (joint too soft for the load?)",
                      leg_->name.c_str(), jt.name.c_str(),
                      q == state->q_cmd_rad[j] ? "commanded" : "deflected", q, jt.lower_rad,
                      jt.upper_rad);
        sum.valid = false;
        break;
      }
    }
    for (int l = 0; l < leg_->num_links() && sum.valid; ++l) {
      const double L = leg_->links[l].length_m;
      const double w = std::hypot(state->deflection_m[2 * l], state->deflection_m[2 * l + 1]);
      if (!(w > options_.max_deflection_ratio * L)) continue;
      std::snprintf(buf, sizeof buf,
                    "leg %s: link %s: tip deflection %.4g mm is %.3g x its length %.4g mm (the "
                    "model holds up to %.3g x): not a small-deflection equilibrium (link too "
                    "soft for the load?)",
                    leg_->name.c_str(), leg_->links[l].name.c_str(), w * 1e3, w / L, L * 1e3,
                    options_.max_deflection_ratio);
      sum.valid = false;
    }
    if (!sum.valid) {
      ok = false;
      sum.status = util::Status(util::StatusCode::kInfeasible, buf);
    }
  }
  sum.converged = ok;
  if (!ok && sum.valid) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "leg %s: statics did not converge (%d iterations, position residual %.3g m, "
                  "balance residual %.3g)",
                  leg_->name.c_str(), sum.iterations, sum.residual_m, sum.balance_residual);
    if (!ik_status.ok())
      sum.status = ik_status;
    else
      sum.status = util::Status(util::StatusCode::kNoConvergence, buf);
  }
  return sum;
}

LegStaticsSummary LegStaticsSolver::SolveInverse(const Eigen::Vector3d& body_p_target_m,
                                                 const Eigen::Vector3d& force_N, LegState* state) {
  return Solve(Mode::kInverse, body_p_target_m, force_N, nullptr, state);
}

LegStaticsSummary LegStaticsSolver::SolveForward(const Eigen::Ref<const Eigen::VectorXd>& q_cmd_rad,
                                                 const Eigen::Vector3d& force_N, LegState* state) {
  FGC_CHECK(q_cmd_rad.size() == leg_->num_joints(),
            "q_cmd has " + std::to_string(q_cmd_rad.size()) + " entries, leg " + leg_->name +
                " has " + std::to_string(leg_->num_joints()) + " joints");
  return Solve(Mode::kForward, Eigen::Vector3d::Zero(), force_N, q_cmd_rad.data(), state);
}

LegStaticsSummary LegStaticsSolver::SolveFootForce(
    const Eigen::Ref<const Eigen::VectorXd>& q_cmd_rad, const Eigen::Vector3d& body_p_foot_m,
    LegState* state) {
  FGC_CHECK(q_cmd_rad.size() == leg_->num_joints(),
            "q_cmd has " + std::to_string(q_cmd_rad.size()) + " entries, leg " + leg_->name +
                " has " + std::to_string(leg_->num_joints()) + " joints");
  return Solve(Mode::kFootForce, body_p_foot_m, Eigen::Vector3d::Zero(), q_cmd_rad.data(), state);
}

}  // namespace fgc::model
