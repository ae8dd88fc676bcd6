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
#include "model/robot_sag.h"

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
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "sag: %s, %d iterations, residual %.3g; roll %.4f deg, pitch %.4f deg, yaw %.4f "
                "deg, CoM offset (%.4f, %.4f, %.4f) mm",
                converged ? "converged" : "FAILED", iterations, residual, rpy_rad.x() * kDeg,
                rpy_rad.y() * kDeg, rpy_rad.z() * kDeg, com_offset_m.x() * 1e3,
                com_offset_m.y() * 1e3, com_offset_m.z() * 1e3);
  std::string s = buf;
  if (!status.ok()) s += " (" + status.ToString() + ")";
  return s;
}

util::Expected<SagResult> SolveSag(const RobotModel& robot, const SagProblem& problem,
                                   const SagOptions& options) {
  const int n = robot.num_legs();
  // --- Validate the problem (recoverable: it may come from files / flags).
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

  LegStaticsOptions leg_options;
  leg_options.tolerance_m = 1e-14;  // the leg solves must be far below the sag tolerance
  leg_options.tolerance_N = 1e-12;
  leg_options.max_iterations = 40;
  std::vector<LegStaticsSolver> solvers;
  std::vector<int> stance_legs;
  std::vector<Eigen::Vector3d> anchor(n);
  for (int i = 0; i < n; ++i) {
    anchor[i] = problem.nominal_body_p_anchor_m.empty()
                    ? BodyFootPosition<double>(robot.legs[i], robot.bending,
                                               problem.q_cmd_rad[i].data(), nullptr)
                    : problem.nominal_body_p_anchor_m[i];
    if (problem.stance[i]) {
      solvers.emplace_back(robot, i, leg_options);
      stance_legs.push_back(i);
    }
  }
  const int ns = static_cast<int>(stance_legs.size());
  const Eigen::Vector3d W =
      (robot.mass_kg + problem.payload_kg) *
      GravityInBody(options.climbing_angle_rad, robot.gravity_mps2);  // nominal frame, N
  const Eigen::Vector3d& c = robot.body_p_com_m;
  double length_scale = 0.0;  // moment residuals (N m) -> N
  for (int k = 0; k < ns; ++k)
    length_scale = std::max(length_scale, (anchor[stance_legs[k]] - c).norm());
  if (!(length_scale > 0)) length_scale = 0.1;

  SagResult res;
  res.legs.resize(n);
  res.foot_forces_N.assign(n, Eigen::Vector3d::Zero());
  std::vector<LegState> st(ns);
  std::vector<Eigen::Matrix3d> K(ns);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 1> f;  // [force; moment]
  util::Status leg_failure;

  // Evaluates the leg solves and the residual at (R, t); false if a leg fails.
  auto evaluate = [&](const Eigen::Matrix3d& Rv, const Eigen::Vector3d& tv) -> bool {
    Eigen::Vector3d force = Rv.transpose() * W, moment = Eigen::Vector3d::Zero();
    for (int k = 0; k < ns; ++k) {
      const int i = stance_legs[k];
      const Eigen::Vector3d p = Rv.transpose() * (anchor[i] - tv);
      LegStaticsSummary s = solvers[k].SolveFootForce(problem.q_cmd_rad[i], p, &st[k]);
      if (!s.converged) {
        leg_failure = s.status.ok()
                          ? util::Status(util::StatusCode::kNoConvergence,
                                         "leg " + robot.legs[i].name + ": " + s.BriefReport())
                          : s.status;
        return false;
      }
      K[k] = solvers[k].foot_force_jacobian();
      force += st[k].force_N;
      moment += (p - c).cross(st[k].force_N);
    }
    f << force, moment;
    return f.allFinite();
  };
  auto merit_of = [&]() {
    return f.head<3>().squaredNorm() + (f.tail<3>() / length_scale).squaredNorm();
  };
  auto residual_of = [&]() { return f.cwiseAbs().maxCoeff(); };

  if (!evaluate(R, t)) {
    res.status = !leg_failure.ok()
                     ? leg_failure
                     : util::Status(util::StatusCode::kInfeasible,
                                    "sag: the force balance is not finite at the nominal pose "
                                    "(payload or mass too large?)");
    return res.status;
  }
  double merit = merit_of();
  for (int it = 0;; ++it) {
    res.residual = residual_of();
    if (res.residual < options.tolerance) {
      res.converged = true;
      break;
    }
    if (it >= options.max_iterations) break;
    // Jacobian of [force; moment] w.r.t. [dth; dt].
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
    J.block<3, 3>(0, 0) = Hat(R.transpose() * W);
    for (int k = 0; k < ns; ++k) {
      const Eigen::Vector3d p = st[k].body_p_foot_m;
      Eigen::Matrix<double, 3, 6> dp;
      dp << Hat(p), -R.transpose();
      J.topRows<3>() += K[k] * dp;
      J.bottomRows<3>() += (-Hat(st[k].force_N) + Hat(p - c) * K[k]) * dp;
    }
    Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(J);
    if (lu.rank() < 6) {
      std::string names;
      for (int k : stance_legs) names += (names.empty() ? "" : ",") + robot.legs[k].name;
      res.status = util::Status(util::StatusCode::kNoConvergence,
                                "sag: singular equilibrium Jacobian (rank " +
                                    std::to_string(lu.rank()) + "): the stance legs " + names +
                                    " do not hold the body in all 6 DoF; expected stance feet "
                                    "that constrain it (3 or more, not in a line)");
      break;
    }
    const Eigen::Matrix<double, 6, 1> delta = lu.solve(-f);
    double alpha = 1.0;
    bool accepted = false;
    for (int k = 0; k < 30; ++k, alpha *= 0.5) {
      const Eigen::Matrix3d Rn = R * Exp(alpha * delta.head<3>());
      const Eigen::Vector3d tn = t + alpha * delta.tail<3>();
      if (evaluate(Rn, tn)) {
        const double m = merit_of();
        if (m < merit * (1.0 - 1e-4 * alpha)) {
          R = Rn;
          t = tn;
          merit = m;
          accepted = true;
          break;
        }
      }
    }
    res.iterations = it + 1;
    if (!accepted) {
      evaluate(R, t);  // restore the leg states at the current pose
      res.residual = residual_of();
      res.converged = res.residual < options.tolerance;
      break;
    }
  }

  // --- Outputs.
  res.nominal_R_body = R;
  res.nominal_p_body_m = t;
  res.rpy_rad =
      Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                      std::atan2(R(1, 0), R(0, 0)));
  res.com_offset_m = R * c + t - c;
  for (int k = 0; k < ns; ++k) {
    res.legs[stance_legs[k]] = st[k];
    res.foot_forces_N[stance_legs[k]] = st[k].force_N;
  }
  for (int i = 0; i < n; ++i) {
    if (problem.stance[i]) continue;
    // Swing legs carry no load: their feet are at the rigid FK of the commands.
    LegStaticsSolver swing(robot, i);
    swing.SolveForward(problem.q_cmd_rad[i], Eigen::Vector3d::Zero(), &res.legs[i]);
  }
  if (!res.converged && res.status.ok()) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "sag: no convergence after %d iterations (residual %.3g)",
                  res.iterations, res.residual);
    // Steps rejected because a leg left the model's validity: say which and why.
    res.status =
        leg_failure.code() == util::StatusCode::kInfeasible
            ? util::Status(util::StatusCode::kInfeasible, std::string(buf) +
                                                              "; no equilibrium within the model's "
                                                              "validity: " +
                                                              leg_failure.message())
            : util::Status(util::StatusCode::kNoConvergence, buf);
  }
  if (res.converged) {
    // The body cannot move further than a leg reaches: beyond it the "equilibrium" is numerical.
    double reach = std::numeric_limits<double>::infinity();
    for (int k : stance_legs) {
      double r = 0.0;
      for (const Link& l : robot.legs[k].links) r += l.length_m;
      reach = std::min(reach, r);
    }
    if (res.nominal_p_body_m.norm() > reach || res.com_offset_m.norm() > reach) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "sag: the body moved %.4g mm (CoM %.4g mm), more than a stance leg reaches "
                    "(%.4g mm): outside the model's validity (payload too heavy or legs too "
                    "soft?)",
                    res.nominal_p_body_m.norm() * 1e3, res.com_offset_m.norm() * 1e3, reach * 1e3);
      res.converged = false;
      res.status = util::Status(util::StatusCode::kInfeasible, buf);
    }
  }
  if (!res.converged) return res.status;
  return res;
}

}  // namespace fgc::model
