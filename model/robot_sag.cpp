// Whole-robot sag: Newton on the 6-DoF body pose with the exact Jacobian built
// from each stance leg's Cartesian stiffness dF/dp (implicit differentiation of
// its foot-force solve).
//
// Unknown: nominal_T_body = (R, t). Anchor a_i (nominal frame) seen from the
// body: p_i = R^T (a_i - t). Each stance leg, at its command angles with its foot
// held at p_i, needs the surface force F_i (LegStaticsSolver::SolveFootForce).
// Equilibrium in body axes, CoM c, weight W = m g (g from the climbing angle,
// nominal frame):  f = sum F_i + R^T W = 0,  M = sum (p_i - c) x F_i = 0.
// Perturbation R <- R Exp(dth), t <- t + dt:
//   dp_i = [p_i]x dth - R^T dt,  d(R^T W) = [R^T W]x dth,  dF_i = K_i dp_i,
//   dM = sum (-[F_i]x dp_i + [p_i - c]x K_i dp_i).
#include "fgc/model/robot_sag.h"
#include "fgc/util/options_check.h"
#include "fgc/util/units.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace fgc::model {
namespace {

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Matrix3d Exp(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

}  // namespace

std::string SagResult::BriefReport() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "sag: %s, %d iterations, residual %.3g; roll %.4f deg, pitch %.4f deg, yaw %.4f "
                "deg, CoM offset (%.4f, %.4f, %.4f) mm",
                converged ? "converged" : "FAILED", iterations, residual,
                rpy_rad.x() * util::kDegPerRad, rpy_rad.y() * util::kDegPerRad,
                rpy_rad.z() * util::kDegPerRad, com_offset_m.x() * 1e3, com_offset_m.y() * 1e3,
                com_offset_m.z() * 1e3);
  std::string s = buf;
  if (!status.ok()) s += " (" + status.ToString() + ")";
  return s;
}

util::Status SagOptions::Validate() const {
  return util::OptionsCheck()
      .Finite("climbing_angle_rad", climbing_angle_rad, "rad")
      .Positive("tolerance", tolerance, "N, N m")
      .AtLeast("max_iterations", max_iterations, 1);
}

namespace {

// The problem may come from files or flags: a recoverable InvalidArgument, not an assertion.
util::Status CheckSagProblem(const RobotModel& robot, const SagProblem& problem,
                             const SagOptions& options) {
  if (util::Status s = options.Validate(); !s.ok())
    return util::InvalidArgument("sag options: " + s.message());
  const int n = robot.num_legs();
  if (static_cast<int>(problem.q_cmd_rad.size()) != n)
    return util::InvalidArgument("sag: q_cmd_rad has " + std::to_string(problem.q_cmd_rad.size()) +
                                 " legs, robot has " + std::to_string(n));
  if (static_cast<int>(problem.stance.size()) != n)
    return util::InvalidArgument("sag: stance has " + std::to_string(problem.stance.size()) +
                                 " entries, robot has " + std::to_string(n) + " legs");
  if (!problem.nominal_body_p_anchor_m.empty() &&
      static_cast<int>(problem.nominal_body_p_anchor_m.size()) != n)
    return util::InvalidArgument(
        "sag: nominal_body_p_anchor_m must be empty or have one entry "
        "per leg");
  int num_stance = 0;
  for (int i = 0; i < n; ++i) {
    const LegModel& leg = robot.legs[i];
    if (problem.q_cmd_rad[i].size() != leg.num_joints() || !problem.q_cmd_rad[i].allFinite())
      return util::InvalidArgument("sag: leg " + leg.name + ": q_cmd needs " +
                                   std::to_string(leg.num_joints()) + " finite angles");
    if (!problem.nominal_body_p_anchor_m.empty() && !problem.nominal_body_p_anchor_m[i].allFinite())
      return util::InvalidArgument("sag: leg " + leg.name + ": anchor is not finite");
    num_stance += problem.stance[i] ? 1 : 0;
  }
  if (num_stance == 0) return util::InvalidArgument("sag: no stance leg");
  if (!(problem.payload_kg >= 0.0) || !std::isfinite(options.climbing_angle_rad))
    return util::InvalidArgument("sag: payload must be >= 0 and the climbing angle finite");
  return util::Status();
}

// The equilibrium residual f(R, t) = [force; moment] of the body pose and its Jacobian, with
// one foot-force solver per stance leg (their states are the last evaluation's).
class SagSystem {
 public:
  SagSystem(const RobotModel& robot, const SagProblem& problem, const SagOptions& options)
      : robot_(robot), problem_(problem), anchor_(robot.num_legs()) {
    LegStaticsOptions leg_options;
    leg_options.tolerance_m = 1e-14;  // the leg solves must be far below the sag tolerance
    leg_options.tolerance_N = 1e-12;
    leg_options.max_iterations = 40;
    for (int i = 0; i < robot.num_legs(); ++i) {
      anchor_[i] = problem.nominal_body_p_anchor_m.empty()
                       ? BodyFootPosition<double>(robot.legs[i], robot.bending,
                                                  problem.q_cmd_rad[i].data(), nullptr)
                       : problem.nominal_body_p_anchor_m[i];
      if (problem.stance[i]) {
        solvers_.emplace_back(robot, i, leg_options);
        stance_legs_.push_back(i);
      }
    }
    const int ns = num_stance();
    W_ = (robot.mass_kg + problem.payload_kg) *
         GravityInBody(options.climbing_angle_rad, robot.gravity_mps2);  // nominal frame, N
    length_scale_ = 0.0;  // moment residuals (N m) -> N
    for (int k = 0; k < ns; ++k)
      length_scale_ = std::max(length_scale_, (anchor_[stance_legs_[k]] - com()).norm());
    if (!(length_scale_ > 0)) length_scale_ = 0.1;
    st_.resize(ns);
    K_.resize(ns);
  }

  int num_stance() const { return static_cast<int>(stance_legs_.size()); }
  const std::vector<int>& stance_legs() const { return stance_legs_; }
  const LegState& state(int k) const { return st_[k]; }
  const util::Status& leg_failure() const { return leg_failure_; }

  // Leg solves and residual at (R, t); false if a leg fails (leg_failure() says why).
  bool Evaluate(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
    Eigen::Vector3d force = R.transpose() * W_, moment = Eigen::Vector3d::Zero();
    for (int k = 0; k < num_stance(); ++k) {
      const int i = stance_legs_[k];
      const Eigen::Vector3d p = R.transpose() * (anchor_[i] - t);
      LegStaticsSummary s = solvers_[k].SolveFootForce(problem_.q_cmd_rad[i], p, &st_[k]);
      if (!s.converged) {
        leg_failure_ = s.status.ok()
                           ? util::Status(util::StatusCode::kNoConvergence,
                                          "leg " + robot_.legs[i].name + ": " + s.BriefReport())
                           : s.status;
        return false;
      }
      K_[k] = solvers_[k].foot_force_jacobian();
      force += st_[k].force_N;
      moment += (p - com()).cross(st_[k].force_N);
    }
    f_ << force, moment;
    return f_.allFinite();
  }
  double Merit() const {
    return f_.head<3>().squaredNorm() + (f_.tail<3>() / length_scale_).squaredNorm();
  }
  double Residual() const { return f_.cwiseAbs().maxCoeff(); }
  const Eigen::Matrix<double, 6, 1>& residual_vector() const { return f_; }

  // d[force; moment] / d[dth; dt] at the last evaluation (R its rotation).
  Eigen::Matrix<double, 6, 6> Jacobian(const Eigen::Matrix3d& R) const {
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
    J.block<3, 3>(0, 0) = Hat(R.transpose() * W_);
    for (int k = 0; k < num_stance(); ++k) {
      const Eigen::Vector3d p = st_[k].body_p_foot_m;
      Eigen::Matrix<double, 3, 6> dp;
      dp << Hat(p), -R.transpose();
      J.topRows<3>() += K_[k] * dp;
      J.bottomRows<3>() += (-Hat(st_[k].force_N) + Hat(p - com()) * K_[k]) * dp;
    }
    return J;
  }

  std::string StanceNames() const {
    std::string names;
    for (int k : stance_legs_) names += (names.empty() ? "" : ",") + robot_.legs[k].name;
    return names;
  }

 private:
  const Eigen::Vector3d& com() const { return robot_.body_p_com_m; }

  const RobotModel& robot_;
  const SagProblem& problem_;
  std::vector<Eigen::Vector3d> anchor_;
  std::vector<LegStaticsSolver> solvers_;
  std::vector<int> stance_legs_;
  Eigen::Vector3d W_;
  double length_scale_ = 0.0;
  std::vector<LegState> st_;
  std::vector<Eigen::Matrix3d> K_;
  Eigen::Matrix<double, 6, 1> f_;  // [force; moment]
  util::Status leg_failure_;
};

// Damped Newton on the body pose from the evaluated start (R, t): Armijo backtracking on the
// merit; fills converged, iterations, residual and, for a singular Jacobian, status.
void NewtonOnBodyPose(SagSystem& sys, const SagOptions& options, Eigen::Matrix3d* R,
                      Eigen::Vector3d* t, SagResult* res) {
  double merit = sys.Merit();
  for (int it = 0;; ++it) {
    res->residual = sys.Residual();
    if (res->residual < options.tolerance) {
      res->converged = true;
      break;
    }
    if (it >= options.max_iterations) break;
    Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(sys.Jacobian(*R));
    if (lu.rank() < 6) {
      res->status =
          util::Status(util::StatusCode::kNoConvergence,
                       "sag: singular equilibrium Jacobian (rank " + std::to_string(lu.rank()) +
                           "): the stance legs " + sys.StanceNames() +
                           " do not hold the body in all 6 DoF; expected stance feet "
                           "that constrain it (3 or more, not in a line)");
      break;
    }
    const Eigen::Matrix<double, 6, 1> delta = lu.solve(-sys.residual_vector());
    double alpha = 1.0;
    bool accepted = false;
    for (int k = 0; k < 30; ++k, alpha *= 0.5) {
      const Eigen::Matrix3d Rn = *R * Exp(alpha * delta.head<3>());
      const Eigen::Vector3d tn = *t + alpha * delta.tail<3>();
      if (sys.Evaluate(Rn, tn)) {
        const double m = sys.Merit();
        if (m < merit * (1.0 - 1e-4 * alpha)) {
          *R = Rn;
          *t = tn;
          merit = m;
          accepted = true;
          break;
        }
      }
    }
    res->iterations = it + 1;
    if (!accepted) {
      sys.Evaluate(*R, *t);  // restore the leg states at the current pose
      res->residual = sys.Residual();
      res->converged = res->residual < options.tolerance;
      break;
    }
  }
}

// Pose, attitude, leg states and foot forces of the final pose; swing feet at their rigid FK.
void FillSagOutputs(const RobotModel& robot, const SagProblem& problem, const SagSystem& sys,
                    const Eigen::Matrix3d& R, const Eigen::Vector3d& t, SagResult* res) {
  const Eigen::Vector3d& c = robot.body_p_com_m;
  res->nominal_R_body = R;
  res->nominal_p_body_m = t;
  res->rpy_rad = util::RpyFromRotation(R);
  res->com_offset_m = R * c + t - c;
  for (int k = 0; k < sys.num_stance(); ++k) {
    res->legs[sys.stance_legs()[k]] = sys.state(k);
    res->foot_forces_N[sys.stance_legs()[k]] = sys.state(k).force_N;
  }
  for (int i = 0; i < robot.num_legs(); ++i) {
    if (problem.stance[i]) continue;
    // Swing legs carry no load: their feet are at the rigid FK of the commands.
    LegStaticsSolver swing(robot, i);
    swing.SolveForward(problem.q_cmd_rad[i], Eigen::Vector3d::Zero(), &res->legs[i]);
  }
}

// Why an unconverged solve stopped (steps rejected because a leg left the model's validity say
// which and why), and the reach check of a converged one: the body cannot move further than a leg
// reaches, beyond it the "equilibrium" is numerical.
void FinishSagStatus(const RobotModel& robot, const SagSystem& sys, SagResult* res) {
  if (!res->converged && res->status.ok()) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "sag: no convergence after %d iterations (residual %.3g)",
                  res->iterations, res->residual);
    const util::Status& leg_failure = sys.leg_failure();
    res->status =
        leg_failure.code() == util::StatusCode::kInfeasible
            ? util::Status(util::StatusCode::kInfeasible, std::string(buf) +
                                                              "; no equilibrium within the model's "
                                                              "validity: " +
                                                              leg_failure.message())
            : util::Status(util::StatusCode::kNoConvergence, buf);
  }
  if (!res->converged) return;
  double reach = std::numeric_limits<double>::infinity();
  for (int k : sys.stance_legs()) {
    double r = 0.0;
    for (const Link& l : robot.legs[k].links) r += l.length_m;
    reach = std::min(reach, r);
  }
  if (res->nominal_p_body_m.norm() > reach || res->com_offset_m.norm() > reach) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "sag: the body moved %.4g mm (CoM %.4g mm), more than a stance leg reaches "
                  "(%.4g mm): outside the model's validity (payload too heavy or legs too "
                  "soft?)",
                  res->nominal_p_body_m.norm() * 1e3, res->com_offset_m.norm() * 1e3, reach * 1e3);
    res->converged = false;
    res->status = util::Status(util::StatusCode::kInfeasible, buf);
  }
}

}  // namespace

util::Expected<SagResult> SolveSag(const RobotModel& robot, const SagProblem& problem,
                                   const SagOptions& options) {
  if (util::Status s = CheckSagProblem(robot, problem, options); !s.ok()) return s;
  SagSystem sys(robot, problem, options);
  SagResult res;
  res.legs.resize(robot.num_legs());
  res.foot_forces_N.assign(robot.num_legs(), Eigen::Vector3d::Zero());
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  if (!sys.Evaluate(R, t)) {
    return !sys.leg_failure().ok()
               ? sys.leg_failure()
               : util::Status(util::StatusCode::kInfeasible,
                              "sag: the force balance is not finite at the nominal pose "
                              "(payload or mass too large?)");
  }
  NewtonOnBodyPose(sys, options, &R, &t, &res);
  FillSagOutputs(robot, problem, sys, R, t, &res);
  FinishSagStatus(robot, sys, &res);
  if (!res.converged) return res.status;
  return res;
}

}  // namespace fgc::model
