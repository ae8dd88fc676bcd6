#pragma once
// Predicted foot displacement of a bench-test case from the compliant model's
// exact forward statics, and its Ceres residual with automatic derivatives.
//
// Forward statics (model::LegStaticsSolver::SolveForward) gives the deflected
// state x* = [omega; q_t] for the loaded and the reference force. The residual
// functor, templated on T (double or ceres::Jet), takes that converged state
// and performs ONE Newton step of the equilibrium
//   g(x, theta) = [K_omega(theta) omega; K_q(theta) (q_t - q_cmd)] - J(x)^T F = 0
// in T: x_T = x* - H^-1 g(x*, theta_T), H = dg/dx at x*. The value is x* (g = 0
// at convergence) and the derivative is exactly the implicit-function theorem's
// dx/dtheta = -H^-1 dg/dtheta; the foot then comes from the model's templated FK
// in T. H's second-order term d(J^T F)/dx is a central difference of the
// model's Jacobians (it only scales derivatives; checked in the tests).

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "fgc/calib/experiment.h"
#include "fgc/model/leg_kinematics.h"
#include "fgc/model/leg_statics.h"
#include "fgc/model/robot_model.h"
#include "fgc/util/status.h"

namespace fgc::calib {

struct BenchPrediction {
  Eigen::Vector3d body_p_foot_loaded_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d body_p_foot_reference_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d displacement_m = Eigen::Vector3d::Zero();  // loaded - reference
  // Orientation of the last link's tip frame (body frame), loaded and reference,
  // and the rotation vector of dR = R_loaded R_reference^T (body axes, rad).
  Eigen::Matrix3d body_R_foot_loaded = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d body_R_foot_reference = Eigen::Matrix3d::Identity();
  Eigen::Vector3d rotation_rad = Eigen::Vector3d::Zero();
  int iterations = 0;
};

// Rotation vector (axis * angle) of a rotation matrix, for double and Jets
// (ceres::RotationMatrixToAngleAxis: exact derivatives, also near identity).
template <typename T>
Eigen::Matrix<T, 3, 1> RotationVector(const Eigen::Matrix<T, 3, 3>& R) {
  Eigen::Matrix<T, 3, 1> v;
  ceres::RotationMatrixToAngleAxis(R.data(), v.data());  // Eigen: column-major, as Ceres expects
  return v;
}

// Double-precision prediction for one case (leg_index and q_cmd resolved).
util::Expected<BenchPrediction> PredictBenchCase(const model::RobotModel& robot, const BenchCase& c,
                                                 const model::LegStaticsOptions& options = {});

namespace detail {

inline double Value(double v) { return v; }
template <typename T, int N>
double Value(const ceres::Jet<T, N>& v) {
  return Value(v.a);
}

// Converged deflected state of one leg under a force, with what the Newton
// step in T needs: G = J^T F at x*, and H = K - dG/dx.
struct EquilibriumState {
  Eigen::VectorXd omega_m;  // 2 * links
  Eigen::VectorXd q_actual_rad;
  Eigen::VectorXd JtF;  // [J_omega^T F; J_q^T F]
  Eigen::MatrixXd H;    // tangent stiffness (n x n)
  bool rigid = false;   // zero force: x* = (0, q_cmd), no step needed
};

// Solves forward statics with stiffness k_local = [k_x(l0), k_z(l0), ..., k_q(j0), ...]
// (tip stiffness N/m and joint N m/rad) on a one-leg robot.
util::Status SolveEquilibrium(const model::RobotModel& one_leg_robot,
                              const Eigen::VectorXd& k_local, const Eigen::VectorXd& q_cmd,
                              const Eigen::Vector3d& force_N, EquilibriumState* state);

// Residual of one case: r = W (m_pred - m_meas), m = displacement (3, m) or
// [displacement (m); rotation vector of dR (rad)] (6) when the case has a
// rotation or `rotation_rows` asks for it (planning); W = whitening (rows x rows).
// Parameter blocks (size 1 each): log of the leg's local entries
// [EI_x(l0), EI_z(l0), ..., k_q(j0), ...] in this order.
class BenchCaseResidual {
 public:
  BenchCaseResidual(const model::RobotModel& robot, const BenchCase& c, const Eigen::MatrixXd& W);

  int num_parameters() const { return num_entries_; }
  int num_residuals() const { return static_cast<int>(W_.rows()); }

  template <typename T>
  bool operator()(T const* const* params, T* residual) const {
    const int nl = leg().num_links(), n = num_entries_;
    Eigen::VectorXd k_local(n);
    std::vector<T> k_T(n);
    for (int i = 0; i < n; ++i) {
      using std::exp;
      const T v = exp(params[i][0]);
      k_T[i] = i < 2 * nl ? v * T(3.0 / std::pow(leg().links[i / 2].length_m, 3)) : v;
      k_local[i] = Value(k_T[i]);
    }
    Eigen::Matrix<T, 3, 3> R_l, R_u;
    Eigen::Matrix<T, 3, 1> p_l, p_u;
    if (!FootInT<T>(k_local, k_T, case_.force_N, &R_l, &p_l) ||
        !FootInT<T>(k_local, k_T, case_.reference_force_N, &R_u, &p_u))
      return false;  // forward statics failed: Ceres rejects the step
    const int m = num_residuals();
    Eigen::Matrix<T, Eigen::Dynamic, 1> e(m);
    e.template head<3>() = (p_l - p_u) - case_.measured_displacement_m.cast<T>();
    if (m == 6) {
      const Eigen::Matrix<T, 3, 3> dR = R_l * R_u.transpose();
      e.template tail<3>() = RotationVector<T>(dR) - case_.measured_rotation_rad.cast<T>();
    }
    const Eigen::Matrix<T, Eigen::Dynamic, 1> r = W_.cast<T>() * e;
    for (int i = 0; i < m; ++i) residual[i] = r[i];
    return true;
  }

 private:
  const model::LegModel& leg() const { return robot_.legs[0]; }

  template <typename T>
  bool FootInT(const Eigen::VectorXd& k_local, const std::vector<T>& k_T,
               const Eigen::Vector3d& force, Eigen::Matrix<T, 3, 3>* R,
               Eigen::Matrix<T, 3, 1>* p) const {
    const int nl = leg().num_links(), nj = leg().num_joints(), n = num_entries_;
    std::vector<T> q(nj), w(2 * nl);
    if (force.squaredNorm() == 0.0) {
      for (int j = 0; j < nj; ++j) q[j] = T(case_.q_cmd_rad[j]);
      model::ShoulderFootPose<T>(leg(), robot_.bending, q.data(), nullptr, R, p);
    } else {
      EquilibriumState s;
      if (!SolveEquilibrium(robot_, k_local, case_.q_cmd_rad, force, &s).ok()) return false;
      // g(x*, theta_T) in T, then x_T = x* - H^-1 g.
      std::vector<T> g(n);
      for (int i = 0; i < 2 * nl; ++i) g[i] = k_T[i] * T(s.omega_m[i]) - T(s.JtF[i]);
      for (int j = 0; j < nj; ++j)
        g[2 * nl + j] =
            k_T[2 * nl + j] * T(s.q_actual_rad[j] - case_.q_cmd_rad[j]) - T(s.JtF[2 * nl + j]);
      const Eigen::MatrixXd Hinv = s.H.inverse();
      for (int i = 0; i < n; ++i) {
        T step(0.0);
        for (int k = 0; k < n; ++k) step += T(Hinv(i, k)) * g[k];
        if (i < 2 * nl)
          w[i] = T(s.omega_m[i]) - step;
        else
          q[i - 2 * nl] = T(s.q_actual_rad[i - 2 * nl]) - step;
      }
      model::ShoulderFootPose<T>(leg(), robot_.bending, q.data(), w.data(), R, p);
    }
    *R = leg().body_R_shoulder.cast<T>() * (*R);
    *p = leg().body_R_shoulder.cast<T>() * (*p) + leg().body_p_shoulder_m.cast<T>();
    return true;
  }

  model::RobotModel robot_;  // one-leg copy (the case's leg)
  BenchCase case_;
  Eigen::MatrixXd W_;
  int num_entries_ = 0;
};

}  // namespace detail

// Dynamic-autodiff cost function for one case (blocks as in BenchCaseResidual);
// whitening.rows() residuals: 3 (displacement) or 6 (+ rotation).
ceres::CostFunction* MakeBenchCaseCost(const model::RobotModel& robot, const BenchCase& c,
                                       const Eigen::MatrixXd& whitening);

}  // namespace fgc::calib
