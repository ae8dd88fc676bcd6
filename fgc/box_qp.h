#pragma once
// Exact primal active-set solver for small box-constrained, strictly convex QPs:
//
//   minimise 0.5 x^T H x + g^T x   subject to   lo <= x <= hi,
//
// H symmetric positive definite, n <= kMaxQpVariables. All storage is fixed-size
// (no heap allocation after construction), so it can run in a control loop.
// The result carries a KKT certificate: with multipliers y (y_j > 0 pushes x_j
// up from its lower bound, y_j < 0 pushes it down from its upper bound)
//   stationarity     |H x + g - y|_inf
//   complementarity  max_j max(y_j,0)(x_j - lo_j) + max(-y_j,0)(hi_j - x_j)
//   primal           max_j max(lo_j - x_j, x_j - hi_j, 0)
// all zero (to rounding) at the optimum.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include "fgc/util/status.h"

namespace fgc {

// 8 legs x 3 force components.
inline constexpr int kMaxQpVariables = 24;

using QpMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxQpVariables, kMaxQpVariables>;
using QpVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxQpVariables, 1>;

enum class BoxQpStatus {
  kSolved,         // KKT point found (the unique minimiser)
  kEmptyBox,       // some lo_j > hi_j: no feasible point
  kNonConvex,      // H (restricted to the free variables) is not positive definite
  kMaxIterations,  // active-set changes exceeded BoxQpOptions::max_iterations
  kInvalidInput,   // sizes, NaN/Inf entries
};
const char* ToString(BoxQpStatus status);

enum class BoundState : std::int8_t { kFree = 0, kLower = 1, kUpper = 2 };

struct BoxQpOptions {
  // Maximum number of active-set changes (each costs one small Cholesky).
  int max_iterations = 200;
  // A Cholesky pivot below pivot_tolerance * max_j H_jj declares H not positive
  // definite (status kNonConvex). Dimensionless.
  double pivot_tolerance = 1e-14;
  // Multiplier sign tolerance, relative to max(1, |g|_inf, |H|_max |x|_inf).
  double dual_tolerance = 1e-13;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct BoxQpKkt {
  double stationarity = 0.0;
  double complementarity = 0.0;
  double primal_infeasibility = 0.0;
  double Max() const;
};

// KKT residuals of a candidate (x, y) for the QP (independent of the solver).
BoxQpKkt EvaluateBoxQpKkt(const Eigen::Ref<const Eigen::MatrixXd>& H,
                          const Eigen::Ref<const Eigen::VectorXd>& g,
                          const Eigen::Ref<const Eigen::VectorXd>& lo,
                          const Eigen::Ref<const Eigen::VectorXd>& hi,
                          const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& y);

struct BoxQpSummary {
  BoxQpStatus status = BoxQpStatus::kInvalidInput;
  bool converged = false;  // status == kSolved
  int iterations = 0;      // active-set changes + subproblem solves
  int num_lower = 0;       // variables at their lower bound
  int num_upper = 0;       // variables at their upper bound
  double objective = 0.0;  // 0.5 x^T H x + g^T x
  BoxQpKkt kkt;
  std::string BriefReport() const;
};

class BoxQpSolver {
 public:
  explicit BoxQpSolver(BoxQpOptions options = {});

  // Solves the QP. `x` on input is the starting point when it has size n (it is
  // clipped into the box; variables that land on a bound start in the working
  // set, so passing the previous solution warm-starts with its active set);
  // any other size means a cold start from the projection of 0. On output `x`
  // holds the solution (size n). H must be symmetric; only its lower triangle
  // and diagonal are read for the factorisations, all of it for the gradient.
  BoxQpSummary Solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                     const Eigen::Ref<const Eigen::VectorXd>& g,
                     const Eigen::Ref<const Eigen::VectorXd>& lo,
                     const Eigen::Ref<const Eigen::VectorXd>& hi, QpVector* x);

  // After Solve: multipliers y (size n, sign convention above) and the bound
  // state of each variable.
  const QpVector& multipliers() const { return y_; }
  BoundState bound_state(int j) const { return state_[j]; }

  const BoxQpOptions& options() const { return options_; }

 private:
  // Minimises over the free variables with the others fixed; false when the
  // reduced Hessian is not positive definite.
  bool SolveSubproblem(const Eigen::Ref<const Eigen::MatrixXd>& H,
                       const Eigen::Ref<const Eigen::VectorXd>& g, const QpVector& x, int n,
                       double pivot_floor);

  BoxQpOptions options_;
  BoundState state_[kMaxQpVariables] = {};
  int free_[kMaxQpVariables] = {};
  int num_free_ = 0;
  QpMatrix L_;    // Cholesky factor of H restricted to the free set
  QpVector rhs_;  // reduced right-hand side, then the subproblem minimiser
  QpVector y_;    // multipliers / gradient
};

}  // namespace fgc
