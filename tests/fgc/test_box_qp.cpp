// Tests of the box-constrained QP solver: KKT certificate on seeded random
// problems, brute-force enumeration of active sets, warm start, statuses, and
// equality with Ceres on the force-distribution least-squares form.
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "fgc/box_qp.h"

using namespace fgc;

namespace {

struct RandomQp {
  Eigen::MatrixXd H;
  Eigen::VectorXd g, lo, hi;
};

// SPD H = M M^T + 0.1 I; bounds around 0 so that a good share are active.
RandomQp MakeQp(std::mt19937& rng, int n) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.1, 1.5);
  RandomQp q;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = N(rng);
  q.H = M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  q.g.resize(n), q.lo.resize(n), q.hi.resize(n);
  for (int i = 0; i < n; ++i) {
    q.g(i) = 3.0 * N(rng);
    q.lo(i) = -U(rng);
    q.hi(i) = U(rng);
  }
  return q;
}

double Objective(const RandomQp& q, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(q.H * x) + q.g.dot(x);
}

// Global minimum by enumerating all 3^n assignments free/lower/upper: for each,
// solve the reduced system and keep the best feasible point (no KKT sign test,
// so the selection does not share the solver's logic).
Eigen::VectorXd BruteForce(const RandomQp& q) {
  const int n = static_cast<int>(q.g.size());
  int total = 1;
  for (int i = 0; i < n; ++i) total *= 3;
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;
  for (int code = 0; code < total; ++code) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<int> fr;
    int c = code;
    for (int i = 0; i < n; ++i, c /= 3) {
      if (c % 3 == 1)
        x(i) = q.lo(i);
      else if (c % 3 == 2)
        x(i) = q.hi(i);
      else
        fr.push_back(i);
    }
    const int m = static_cast<int>(fr.size());
    if (m > 0) {
      Eigen::MatrixXd Hff(m, m);
      Eigen::VectorXd r(m);
      for (int a = 0; a < m; ++a) {
        r(a) = -q.g(fr[a]);
        for (int j = 0; j < n; ++j) {
          bool is_free = std::find(fr.begin(), fr.end(), j) != fr.end();
          if (!is_free) r(a) -= q.H(fr[a], j) * x(j);
        }
        for (int b = 0; b < m; ++b) Hff(a, b) = q.H(fr[a], fr[b]);
      }
      Eigen::VectorXd xf = Hff.ldlt().solve(r);
      for (int a = 0; a < m; ++a) x(fr[a]) = xf(a);
    }
    bool feasible = true;
    for (int i = 0; i < n; ++i) feasible &= x(i) >= q.lo(i) - 1e-12 && x(i) <= q.hi(i) + 1e-12;
    if (feasible && Objective(q, x) < best) {
      best = Objective(q, x);
      best_x = x;
    }
  }
  return best_x;
}

}  // namespace

TEST(BoxQp, KktCertificateOnSeededRandomProblems) {
  std::mt19937 rng(12345);
  BoxQpSolver solver;
  int total_active = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % kMaxQpVariables;
    RandomQp q = MakeQp(rng, n);
    QpVector x;
    BoxQpSummary s = solver.Solve(q.H, q.g, q.lo, q.hi, &x);
    ASSERT_TRUE(s.converged) << "trial " << trial << ": " << s.BriefReport();
    // Recompute the certificate from scratch with the returned multipliers.
    Eigen::VectorXd xv = x, yv = solver.multipliers();
    BoxQpKkt k = EvaluateBoxQpKkt(q.H, q.g, q.lo, q.hi, xv, yv);
    const double scale = 1.0 + q.g.cwiseAbs().maxCoeff();
    EXPECT_LT(k.stationarity, 1e-10 * scale) << "trial " << trial;
    EXPECT_LT(k.complementarity, 1e-10 * scale) << "trial " << trial;
    EXPECT_LE(k.primal_infeasibility, 0.0) << "trial " << trial;
    // Multiplier signs match the bound each variable sits on.
    for (int j = 0; j < n; ++j) {
      if (yv(j) > 0) {
        EXPECT_EQ(xv(j), q.lo(j));
      }
      if (yv(j) < 0) {
        EXPECT_EQ(xv(j), q.hi(j));
      }
    }
    total_active += s.num_lower + s.num_upper;
  }
  EXPECT_GT(total_active, 300);  // the problems really exercise the bounds
}

TEST(BoxQp, MatchesBruteForceEnumerationForSmallSizes) {
  std::mt19937 rng(777);
  BoxQpSolver solver;
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 1 + trial % 6;
    RandomQp q = MakeQp(rng, n);
    QpVector x;
    ASSERT_TRUE(solver.Solve(q.H, q.g, q.lo, q.hi, &x).converged);
    Eigen::VectorXd ref = BruteForce(q);
    ASSERT_EQ(ref.size(), n);
    EXPECT_LT((Eigen::VectorXd(x) - ref).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
  }
}

TEST(BoxQp, WarmStartGivesSameSolutionInFewerIterations) {
  std::mt19937 rng(4242);
  BoxQpSolver solver;
  int cold_iters = 0, warm_iters = 0;
  for (int trial = 0; trial < 50; ++trial) {
    RandomQp q = MakeQp(rng, 12);
    QpVector x;
    BoxQpSummary cold = solver.Solve(q.H, q.g, q.lo, q.hi, &x);
    ASSERT_TRUE(cold.converged);
    QpVector x_cold = x;
    // Perturb the problem slightly, as between two control ticks.
    q.g *= 1.001;
    QpVector x_ref;
    BoxQpSummary ref = solver.Solve(q.H, q.g, q.lo, q.hi, &x_ref);
    QpVector x_warm = x_cold;
    BoxQpSummary warm = solver.Solve(q.H, q.g, q.lo, q.hi, &x_warm);
    ASSERT_TRUE(warm.converged);
    EXPECT_LT((x_warm - x_ref).cwiseAbs().maxCoeff(), 1e-10);
    cold_iters += ref.iterations;
    warm_iters += warm.iterations;
  }
  EXPECT_LT(warm_iters, cold_iters);
}

TEST(BoxQp, ReportsEmptyBoxNonConvexAndBadInput) {
  BoxQpSolver solver;
  Eigen::Matrix2d H = Eigen::Matrix2d::Identity();
  Eigen::Vector2d g(1, 1), lo(-1, 2), hi(1, 1);
  QpVector x;
  EXPECT_EQ(solver.Solve(H, g, lo, hi, &x).status, BoxQpStatus::kEmptyBox);
  lo << -1, -1;
  Eigen::Matrix2d Hn;
  Hn << 1, 0, 0, -1;  // indefinite
  EXPECT_EQ(solver.Solve(Hn, g, lo, hi, &x).status, BoxQpStatus::kNonConvex);
  g(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.Solve(H, g, lo, hi, &x).status, BoxQpStatus::kInvalidInput);
  Eigen::Vector3d g3(1, 1, 1);
  EXPECT_EQ(solver.Solve(H, g3, lo, hi, &x).status, BoxQpStatus::kInvalidInput);
}

TEST(BoxQp, FixedVariablesAndInfiniteBounds) {
  BoxQpSolver solver;
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity() * 2.0;
  Eigen::Vector3d g(-4, 4, 0);
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo(-inf, -inf, 0.5), hi(inf, 1.0, 0.5);
  QpVector x;
  BoxQpSummary s = solver.Solve(H, g, lo, hi, &x);
  ASSERT_TRUE(s.converged);
  // Hand solution: x0 = 2 (unbounded), x1 = -2 (free), x2 = 0.5 (fixed).
  EXPECT_NEAR(x(0), 2.0, 1e-15);
  EXPECT_NEAR(x(1), -2.0, 1e-15);
  EXPECT_EQ(x(2), 0.5);
}

namespace {
// Residual of the equivalent least-squares form of the force QP:
//   r = [sqrt(s) (A f + F_c); sqrt(alpha) f],  cost 0.5 |r|^2.
struct ForceLsResidual {
  Eigen::MatrixXd A;
  Eigen::VectorXd Fc;
  double s, alpha;
  template <typename T>
  bool operator()(T const* const* params, T* r) const {
    const int n = static_cast<int>(A.cols());
    const T* f = params[0];
    for (int i = 0; i < 6; ++i) {
      T v = T(Fc(i));
      for (int j = 0; j < n; ++j) v += A(i, j) * f[j];
      r[i] = std::sqrt(s) * v;
    }
    for (int j = 0; j < n; ++j) r[6 + j] = std::sqrt(alpha) * f[j];
    return true;
  }
};
ceres::Solver::Options CeresOptions() {
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_QR;
  opt.function_tolerance = 1e-16;
  opt.gradient_tolerance = 1e-16;
  opt.parameter_tolerance = 1e-16;
  opt.max_num_iterations = 500;
  return opt;
}
}  // namespace

TEST(BoxQp, EqualsCeresBoundedLeastSquaresOnForceProblems) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  BoxQpSolver solver;
  int with_active = 0, compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int legs = 2 + trial % 3;  // 2..4 stance feet
    const int n = 3 * legs;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, n);
    for (int k = 0; k < legs; ++k) {
      Eigen::Vector3d r(0.115 * (k < 2 ? 1 : -1) + 0.03 * U(rng),
                        0.09 * (k % 2 ? 1 : -1) + 0.01 * U(rng), -0.03);
      A.block<3, 3>(0, 3 * k).setIdentity();
      Eigen::Matrix3d rx;
      rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
      A.block<3, 3>(3, 3 * k) = rx;
    }
    Eigen::VectorXd Fc = Eigen::VectorXd::Zero(6);
    Fc.head<3>() << 0.5 * U(rng), 0.5 * U(rng), 4.7726;
    const double s = trial % 2 ? 500.0 : 50.0, alpha = 1.0;
    // Bounds tight enough (trial-dependent) that some become active.
    const double bound = trial % 3 == 0 ? 1.2 : 5.0;
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, -bound),
                    hi = Eigen::VectorXd::Constant(n, bound);

    Eigen::MatrixXd H = 2.0 * (s * A.transpose() * A + alpha * Eigen::MatrixXd::Identity(n, n));
    Eigen::VectorXd g = 2.0 * s * A.transpose() * Fc;
    QpVector x;
    BoxQpSummary sum = solver.Solve(H, g, lo, hi, &x);
    ASSERT_TRUE(sum.converged);
    with_active += sum.num_lower + sum.num_upper > 0;

    // (1) Ceres with SetParameterLowerBound/UpperBound. Its projected
    // trust-region steps can stall on an active bound short of the optimum
    // (observed here: objective ~4e-3 above it, "step_norm 0"), so on those
    // problems we only require that it does not beat our optimum (the
    // bound-active case is covered by MatchesBruteForceEnumerationForSmallSizes).
    std::vector<double> f(n, 0.0);
    {
      ceres::Problem problem;
      auto* cost = new ceres::DynamicAutoDiffCostFunction<ForceLsResidual>(
          new ForceLsResidual{A, Fc, s, alpha});
      cost->AddParameterBlock(n);
      cost->SetNumResiduals(6 + n);
      problem.AddResidualBlock(cost, nullptr, f.data());
      for (int j = 0; j < n; ++j) {
        problem.SetParameterLowerBound(f.data(), j, lo(j));
        problem.SetParameterUpperBound(f.data(), j, hi(j));
      }
      ceres::Solver::Summary cs;
      ceres::Solve(CeresOptions(), &problem, &cs);
    }
    Eigen::VectorXd fb = Eigen::Map<Eigen::VectorXd>(f.data(), n);
    const double obj_bounded = 0.5 * fb.dot(H * fb) + g.dot(fb);
    EXPECT_GE(obj_bounded, sum.objective - 1e-9 * std::abs(sum.objective)) << "trial " << trial;
    // Bound-active problems are checked against brute-force enumeration above.
    if (sum.num_lower + sum.num_upper > 0) continue;
    for (int j = 0; j < n; ++j) EXPECT_NEAR(x(j), f[j], 1e-6) << "trial " << trial << " j " << j;
    ++compared;
  }
  EXPECT_GT(with_active, 0);
  EXPECT_GT(compared, 15);
}

// Hand-derived optima with known multipliers (issue 18: the multiplier sign and
// the objective's 0.5 were pinned only by the KKT and Ceres comparisons).
//  (a) H = diag(2, 4, 1), g = (-10, 8, 0.5), box [0, 1]^3: separable, the
//      unconstrained minimiser -g_j / H_jj = (5, -2, -0.5) clips to x = (1, 0, 0);
//      y = H x + g = (-8, 8, 0.5): x1 at its upper bound (y < 0 pushes down),
//      x2 and x3 at their lower bounds (y > 0 pushes up); objective
//      0.5 * 2 * 1 - 10 = -9.
//  (b) H = [[2, 1], [1, 2]], g = (-4, 0), box [-1, 1]^2: unconstrained
//      (8/3, -4/3) is outside; with x1 = 1 at its upper bound, x2 minimises
//      x2^2 + x2 -> x2 = -1/2 (free, y2 = 0); y1 = 2 - 1/2 - 4 = -5/2;
//      objective 0.5 (2 - 1 + 0.5) - 4 = -3.25.
TEST(BoxQp, HandDerivedOptimaWithKnownMultipliers) {
  BoxQpSolver solver;
  {
    Eigen::MatrixXd H = Eigen::Vector3d(2, 4, 1).asDiagonal();
    Eigen::VectorXd g = Eigen::Vector3d(-10, 8, 0.5);
    Eigen::VectorXd lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Ones();
    QpVector x;
    const BoxQpSummary s = solver.Solve(H, g, lo, hi, &x);
    ASSERT_TRUE(s.converged) << s.BriefReport();
    EXPECT_LT((x - Eigen::Vector3d(1, 0, 0)).norm(), 1e-14);
    EXPECT_LT((solver.multipliers() - Eigen::Vector3d(-8, 8, 0.5)).norm(), 1e-13);
    EXPECT_EQ(solver.bound_state(0), BoundState::kUpper);
    EXPECT_EQ(solver.bound_state(1), BoundState::kLower);
    EXPECT_EQ(solver.bound_state(2), BoundState::kLower);
    EXPECT_EQ(s.num_upper, 1);
    EXPECT_EQ(s.num_lower, 2);
    EXPECT_NEAR(s.objective, -9.0, 1e-13);
    EXPECT_LT(s.kkt.Max(), 1e-13);
  }
  {
    Eigen::MatrixXd H(2, 2);
    H << 2, 1, 1, 2;
    Eigen::VectorXd g = Eigen::Vector2d(-4, 0);
    Eigen::VectorXd lo = Eigen::Vector2d::Constant(-1), hi = Eigen::Vector2d::Constant(1);
    QpVector x;
    const BoxQpSummary s = solver.Solve(H, g, lo, hi, &x);
    ASSERT_TRUE(s.converged) << s.BriefReport();
    EXPECT_LT((x - Eigen::Vector2d(1, -0.5)).norm(), 1e-14);
    EXPECT_LT((solver.multipliers() - Eigen::Vector2d(-2.5, 0)).norm(), 1e-13);
    EXPECT_EQ(solver.bound_state(0), BoundState::kUpper);
    EXPECT_EQ(solver.bound_state(1), BoundState::kFree);
    EXPECT_NEAR(s.objective, -3.25, 1e-13);
  }
  // A wrong multiplier sign is visible in the independent KKT evaluation.
  {
    Eigen::MatrixXd H = Eigen::Vector3d(2, 4, 1).asDiagonal();
    Eigen::VectorXd g = Eigen::Vector3d(-10, 8, 0.5), x = Eigen::Vector3d(1, 0, 0);
    Eigen::VectorXd lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Ones();
    EXPECT_LT(EvaluateBoxQpKkt(H, g, lo, hi, x, Eigen::Vector3d(-8, 8, 0.5)).Max(), 1e-14);
    EXPECT_GT(EvaluateBoxQpKkt(H, g, lo, hi, x, Eigen::Vector3d(8, -8, -0.5)).Max(), 1.0);
  }
}
