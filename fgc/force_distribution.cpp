#include "fgc/force_distribution.h"
#include "fgc/util/options_check.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>

namespace fgc {

namespace {
std::string StanceNames(const model::RobotModel& robot, const StanceSet& stance) {
  std::vector<std::string> names;
  for (const auto& leg : robot.legs) names.push_back(leg.name);
  return stance.ToString(names);
}
}  // namespace

util::Status ForceDistributionOptions::Validate() const {
  const double asymmetry = (S - S.transpose()).cwiseAbs().maxCoeff();
  return util::OptionsCheck()
      .Finite("climbing_angle_rad", climbing_angle_rad, "rad")
      .That(S.allFinite() && asymmetry <= 1e-12 * (1.0 + S.cwiseAbs().maxCoeff()), "S",
            "a finite symmetric 6x6 matrix", S.allFinite() ? "an asymmetric one" : "non-finite")
      .NonNegative("W_diagonal.x", W_diagonal.x())
      .NonNegative("W_diagonal.y", W_diagonal.y())
      .NonNegative("W_diagonal.z", W_diagonal.z())
      .NonNegative("alpha", alpha)
      .That(
          (lower_N.array() <= upper_N.array()).all() && lower_N.allFinite() && upper_N.allFinite(),
          "lower_N, upper_N", "finite bounds with lower_N <= upper_N per component (N)",
          "lower (" + util::FormatNumber(lower_N.minCoeff()) + " .. " +
              util::FormatNumber(lower_N.maxCoeff()) + "), upper (" +
              util::FormatNumber(upper_N.minCoeff()) + " .. " +
              util::FormatNumber(upper_N.maxCoeff()) + ")")
      .NonNegative("payload_kg", payload_kg, "kg")
      .Positive("wrench_tolerance", wrench_tolerance, "N, N m")
      .Nested("qp", qp.Validate());
}

std::string ForceDistributionSummary::BriefReport() const {
  std::ostringstream os;
  os << "ForceDistribution: " << (status.ok() ? "ok" : status.ToString()) << ", " << num_variables
     << " variables, QP " << ToString(qp.status) << " in " << qp.iterations
     << " iterations, |A f + F_c| " << wrench_residual_norm << ", KKT " << kkt_residual;
  return os.str();
}

ForceDistributor::ForceDistributor(const model::RobotModel& robot, ForceDistributionOptions options)
    : robot_(&robot), options_(options), qp_(options.qp), feasibility_qp_(options.qp) {
  const util::Status valid = options_.Validate();
  FGC_CHECK(valid.ok(), "ForceDistributionOptions: " + valid.message());
  FGC_CHECK(robot.num_legs() >= 1 && robot.num_legs() <= kMaxLegs,
            "ForceDistributor supports 1.." + std::to_string(kMaxLegs) + " legs");
  weight_N_ = (robot.mass_kg + options_.payload_kg) *
              model::GravityInBody(options_.climbing_angle_rad, robot.gravity_mps2);
}

ForceDistributionSummary ForceDistributor::Solve(const StanceSet& stance,
                                                 const LegVectors& body_p_foot_m,
                                                 LegVectors* forces_N) {
  ForceDistributionSummary sum;
  const int num_legs = robot_->num_legs();
  const int k = stance.Count();
  for (int i = 0; i < num_legs; ++i) (*forces_N)[i].setZero();
  if (k == 0) {
    sum.status = util::Status(util::StatusCode::kInfeasible, "no leg in stance");
    return sum;
  }
  const int n = 3 * k;
  sum.num_variables = n;
  A_.setZero(6, n);
  lo_.resize(n);
  hi_.resize(n);
  int col = 0;
  for (int i = 0; i < num_legs; ++i) {
    if (!stance.Has(i)) continue;
    const Eigen::Vector3d r = body_p_foot_m[i] - robot_->body_p_com_m;
    A_.block<3, 3>(0, col).setIdentity();
    // [r x]: moment of the foot force about the CoM.
    A_(3, col + 1) = -r.z(), A_(3, col + 2) = r.y();
    A_(4, col + 0) = r.z(), A_(4, col + 2) = -r.x();
    A_(5, col + 0) = -r.y(), A_(5, col + 1) = r.x();
    lo_.segment<3>(col) = options_.lower_N;
    hi_.segment<3>(col) = options_.upper_N;
    col += 3;
  }
  Eigen::Matrix<double, 6, 1> Fc;
  Fc << weight_N_, Eigen::Vector3d::Zero();

  // 0.5 f^T H f + g^T f with H = 2 (A^T S A + alpha W), g = 2 A^T S F_c (eq. 5).
  H_.noalias() = 2.0 * A_.transpose() * options_.S * A_;
  for (int j = 0; j < n; ++j) H_(j, j) += 2.0 * options_.alpha * options_.W_diagonal(j % 3);
  g_.noalias() = 2.0 * A_.transpose() * (options_.S * Fc);

  if (!options_.warm_start || !have_last_ || last_stance_ != stance || x_.size() != n)
    x_.resize(0);  // cold start
  sum.qp = qp_.Solve(H_, g_, lo_, hi_, &x_);
  sum.kkt_residual = sum.qp.kkt.Max();
  if (!sum.qp.converged) {
    have_last_ = false;
    sum.status =
        util::Status(sum.qp.status == BoxQpStatus::kNonConvex  ? util::StatusCode::kInvalidArgument
                     : sum.qp.status == BoxQpStatus::kEmptyBox ? util::StatusCode::kInfeasible
                                                               : util::StatusCode::kNoConvergence,
                     std::string("force QP: ") + ToString(sum.qp.status) +
                         (sum.qp.status == BoxQpStatus::kNonConvex
                              ? " (S, W, alpha give a Hessian that is not positive definite)"
                              : ""));
    return sum;
  }
  have_last_ = true;
  last_stance_ = stance;
  sum.converged = true;
  sum.wrench_residual.noalias() = A_ * x_;
  sum.wrench_residual += Fc;
  sum.wrench_residual_norm = sum.wrench_residual.norm();

  col = 0;
  for (int i = 0; i < num_legs; ++i) {
    if (!stance.Has(i)) continue;
    (*forces_N)[i] = x_.segment<3>(col);
    for (int a = 0; a < 3; ++a) sum.active[i][a] = qp_.bound_state(col + a);
    col += 3;
  }

  if (options_.check_feasibility &&
      sum.wrench_residual.cwiseAbs().maxCoeff() > options_.wrench_tolerance) {
    // Is exact balance reachable inside the box? First the cheap certificate:
    // the nearest exact balance to the optimum, f - A^T (A A^T)^-1 r.
    Eigen::Matrix<double, 6, 6> AAt;
    AAt.noalias() = A_ * A_.transpose();
    AAt.diagonal().array() += 1e-12 * (1.0 + AAt.diagonal().maxCoeff());
    const Eigen::Matrix<double, 6, 1> lambda = AAt.ldlt().solve(sum.wrench_residual);
    x_feas_ = x_;
    x_feas_.noalias() -= A_.transpose() * lambda;
    Eigen::Matrix<double, 6, 1> r = A_ * x_feas_ + Fc;
    // Rank-deficient A (e.g. two feet): exact balance may be impossible
    // whatever the bounds (the load's moment about the support line).
    const bool geometric = r.cwiseAbs().maxCoeff() > options_.wrench_tolerance;
    bool feasible = !geometric && (x_feas_.array() >= lo_.array()).all() &&
                    (x_feas_.array() <= hi_.array()).all();
    if (geometric) sum.min_wrench_residual = r.cwiseAbs().maxCoeff();
    if (!feasible && !geometric) {
      // Bounded least squares min |A f + F_c|^2 (+ a tiny ridge so the
      // Hessian stays positive definite), started from the optimum.
      H_.noalias() = A_.transpose() * A_;
      const double ridge = 1e-11 * (1.0 + H_.diagonal().maxCoeff());
      H_.diagonal().array() += ridge;
      g_.noalias() = A_.transpose() * Fc;
      x_feas_ = x_;
      BoxQpSummary fs = feasibility_qp_.Solve(H_, g_, lo_, hi_, &x_feas_);
      r = A_ * x_feas_ + Fc;
      sum.min_wrench_residual = r.cwiseAbs().maxCoeff();
      // The ridge shifts the minimiser by ~ridge |f|; allow for it.
      feasible = fs.converged && sum.min_wrench_residual <= options_.wrench_tolerance + 1e-9;
    }
    if (!feasible) {
      std::ostringstream os;
      if (geometric) {
        os << "the stance feet " << StanceNames(*robot_, stance)
           << " cannot balance the load in any way (support too small for the CoM): smallest "
              "wrench residual "
           << sum.min_wrench_residual << " > tolerance " << options_.wrench_tolerance;
      } else {
        os << "the force bounds [" << options_.lower_N.transpose() << "] .. ["
           << options_.upper_N.transpose() << "] N cannot balance the load " << weight_N_.norm()
           << " N on stance legs " << StanceNames(*robot_, stance)
           << ": smallest reachable wrench residual " << sum.min_wrench_residual << " > tolerance "
           << options_.wrench_tolerance;
      }
      sum.status = util::Status(util::StatusCode::kInfeasible, os.str());
      sum.balance_impossible = geometric;
    }
  }
  return sum;
}

}  // namespace fgc
