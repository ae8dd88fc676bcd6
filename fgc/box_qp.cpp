#include "fgc/box_qp.h"
#include "fgc/util/options_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fgc {

const char* ToString(BoxQpStatus status) {
  switch (status) {
    case BoxQpStatus::kSolved:
      return "solved";
    case BoxQpStatus::kEmptyBox:
      return "empty_box";
    case BoxQpStatus::kNonConvex:
      return "non_convex";
    case BoxQpStatus::kMaxIterations:
      return "max_iterations";
    case BoxQpStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

double BoxQpKkt::Max() const {
  return std::max({stationarity, complementarity, primal_infeasibility});
}

BoxQpKkt EvaluateBoxQpKkt(const Eigen::Ref<const Eigen::MatrixXd>& H,
                          const Eigen::Ref<const Eigen::VectorXd>& g,
                          const Eigen::Ref<const Eigen::VectorXd>& lo,
                          const Eigen::Ref<const Eigen::VectorXd>& hi,
                          const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& y) {
  BoxQpKkt k;
  const Eigen::Index n = x.size();
  for (Eigen::Index j = 0; j < n; ++j) {
    const double grad = H.row(j).dot(x) + g(j);
    k.stationarity = std::max(k.stationarity, std::abs(grad - y(j)));
    k.complementarity = std::max(k.complementarity, std::max(y(j), 0.0) * (x(j) - lo(j)) +
                                                        std::max(-y(j), 0.0) * (hi(j) - x(j)));
    k.primal_infeasibility = std::max({k.primal_infeasibility, lo(j) - x(j), x(j) - hi(j)});
  }
  return k;
}

std::string BoxQpSummary::BriefReport() const {
  std::ostringstream os;
  os << "BoxQp: " << ToString(status) << ", iterations " << iterations << ", active " << num_lower
     << " lower / " << num_upper << " upper, objective " << objective << ", KKT residual "
     << kkt.Max();
  return os.str();
}

util::Status BoxQpOptions::Validate() const {
  return util::OptionsCheck()
      .AtLeast("max_iterations", max_iterations, 1)
      .Positive("pivot_tolerance", pivot_tolerance)
      .Positive("dual_tolerance", dual_tolerance);
}

BoxQpSolver::BoxQpSolver(BoxQpOptions options) : options_(options) {
  const util::Status valid = options_.Validate();
  FGC_CHECK(valid.ok(), "BoxQpOptions: " + valid.message());
}

bool BoxQpSolver::SolveSubproblem(const Eigen::Ref<const Eigen::MatrixXd>& H,
                                  const Eigen::Ref<const Eigen::VectorXd>& g, const QpVector& x,
                                  int n, double pivot_floor) {
  const int m = num_free_;
  L_.resize(m, m);
  rhs_.resize(m);
  // Reduced system H_FF x_F = -(g_F + H_FB x_B).
  for (int a = 0; a < m; ++a) {
    const int i = free_[a];
    double r = -g(i);
    for (int j = 0; j < n; ++j) {
      if (state_[j] != BoundState::kFree) r -= H(i, j) * x(j);
    }
    rhs_(a) = r;
    for (int b = 0; b <= a; ++b) L_(a, b) = H(i, free_[b]);
  }
  // In-place Cholesky (lower triangle), then forward/back substitution.
  for (int c = 0; c < m; ++c) {
    double d = L_(c, c);
    for (int k = 0; k < c; ++k) d -= L_(c, k) * L_(c, k);
    if (!(d > pivot_floor)) return false;
    d = std::sqrt(d);
    L_(c, c) = d;
    for (int r = c + 1; r < m; ++r) {
      double s = L_(r, c);
      for (int k = 0; k < c; ++k) s -= L_(r, k) * L_(c, k);
      L_(r, c) = s / d;
    }
  }
  for (int a = 0; a < m; ++a) {
    double s = rhs_(a);
    for (int k = 0; k < a; ++k) s -= L_(a, k) * rhs_(k);
    rhs_(a) = s / L_(a, a);
  }
  for (int a = m - 1; a >= 0; --a) {
    double s = rhs_(a);
    for (int k = a + 1; k < m; ++k) s -= L_(k, a) * rhs_(k);
    rhs_(a) = s / L_(a, a);
  }
  return true;
}

BoxQpSummary BoxQpSolver::Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                                const Eigen::Ref<const Eigen::VectorXd>& g,
                                const Eigen::Ref<const Eigen::VectorXd>& lo,
                                const Eigen::Ref<const Eigen::VectorXd>& hi, QpVector* x_out) {
  BoxQpSummary sum;
  const Eigen::Index n_index = g.size();
  if (n_index < 0 || n_index > kMaxQpVariables || H.rows() != n_index || H.cols() != n_index ||
      lo.size() != n_index || hi.size() != n_index || x_out == nullptr) {
    sum.status = BoxQpStatus::kInvalidInput;
    return sum;
  }
  const int n = static_cast<int>(n_index);
  QpVector& x = *x_out;
  double hmax = 0.0, diag_max = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(g(i)) || std::isnan(lo(i)) || std::isnan(hi(i))) {
      sum.status = BoxQpStatus::kInvalidInput;
      return sum;
    }
    if (lo(i) > hi(i)) {
      sum.status = BoxQpStatus::kEmptyBox;
      return sum;
    }
    diag_max = std::max(diag_max, H(i, i));
    for (int j = 0; j < n; ++j) {
      if (!std::isfinite(H(i, j))) {
        sum.status = BoxQpStatus::kInvalidInput;
        return sum;
      }
      hmax = std::max(hmax, std::abs(H(i, j)));
    }
  }
  if (!(diag_max > 0.0) && n > 0) {
    sum.status = BoxQpStatus::kNonConvex;
    return sum;
  }
  const double pivot_floor = options_.pivot_tolerance * diag_max;

  // Feasible start: clip the warm start (or 0) into the box; variables on a
  // bound form the initial working set.
  if (x.size() != n) x.setZero(n);
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x(i))) x(i) = 0.0;
    if (x(i) <= lo(i)) {
      x(i) = lo(i);
      state_[i] = BoundState::kLower;
    } else if (x(i) >= hi(i)) {
      x(i) = hi(i);
      state_[i] = BoundState::kUpper;
    } else {
      state_[i] = BoundState::kFree;
    }
  }
  y_.setZero(n);

  bool done = false;
  for (int iter = 0; iter < options_.max_iterations; ++iter) {
    sum.iterations = iter + 1;
    num_free_ = 0;
    for (int i = 0; i < n; ++i) {
      if (state_[i] == BoundState::kFree) free_[num_free_++] = i;
    }
    if (!SolveSubproblem(H, g, x, n, pivot_floor)) {
      sum.status = BoxQpStatus::kNonConvex;
      return sum;
    }
    // Longest step towards the subproblem minimiser that stays in the box.
    double step = 1.0;
    int blocking = -1;
    BoundState blocking_state = BoundState::kFree;
    for (int a = 0; a < num_free_; ++a) {
      const int i = free_[a];
      const double p = rhs_(a) - x(i);
      if (rhs_(a) < lo(i)) {
        const double t = (lo(i) - x(i)) / p;
        if (t < step) step = t, blocking = i, blocking_state = BoundState::kLower;
      } else if (rhs_(a) > hi(i)) {
        const double t = (hi(i) - x(i)) / p;
        if (t < step) step = t, blocking = i, blocking_state = BoundState::kUpper;
      }
    }
    if (blocking >= 0) {
      step = std::max(step, 0.0);
      for (int a = 0; a < num_free_; ++a) {
        const int i = free_[a];
        x(i) = std::clamp(x(i) + step * (rhs_(a) - x(i)), lo(i), hi(i));
      }
      x(blocking) = blocking_state == BoundState::kLower ? lo(blocking) : hi(blocking);
      state_[blocking] = blocking_state;
      continue;
    }
    for (int a = 0; a < num_free_; ++a) x(free_[a]) = rhs_(a);
    // At the subproblem minimiser: release the bound with the most wrongly
    // signed multiplier, or stop.
    const double scale = std::max({1.0, g.cwiseAbs().maxCoeff(), hmax * x.cwiseAbs().maxCoeff()});
    const double tol = options_.dual_tolerance * scale;
    int release = -1;
    double worst = tol;
    for (int i = 0; i < n; ++i) {
      if (state_[i] == BoundState::kFree) continue;
      const double grad = H.row(i).dot(x) + g(i);
      const double violation = state_[i] == BoundState::kLower ? -grad : grad;
      if (violation > worst) worst = violation, release = i;
    }
    if (release < 0) {
      done = true;
      break;
    }
    state_[release] = BoundState::kFree;
  }

  sum.objective = 0.0;
  for (int i = 0; i < n; ++i) {
    const double hx = H.row(i).dot(x);  // no temporaries: this runs in control loops
    const double grad = hx + g(i);
    sum.objective += x(i) * (0.5 * hx + g(i));
    y_(i) = state_[i] == BoundState::kFree ? 0.0 : grad;
    if (state_[i] == BoundState::kLower) ++sum.num_lower;
    if (state_[i] == BoundState::kUpper) ++sum.num_upper;
  }
  sum.kkt = EvaluateBoxQpKkt(H, g, lo, hi, x, y_);
  sum.status = done ? BoxQpStatus::kSolved : BoxQpStatus::kMaxIterations;
  sum.converged = done;
  return sum;
}

}  // namespace fgc
