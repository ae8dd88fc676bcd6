#pragma once
// Small dense helpers shared by the bench fit (identify.cpp) and the walking
// fit (walk_fit.cpp).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace fgc::calib {

// Inverse of a symmetric positive semi-definite matrix by eigen-decomposition;
// false when it is numerically singular (smallest eigenvalue <= rel_tol times
// the largest, or no positive eigenvalue). An empty matrix inverts to empty.
inline bool SymmetricInverse(const Eigen::MatrixXd& A, double rel_tol, Eigen::MatrixXd* inv) {
  if (A.rows() == 0) {
    inv->resize(0, 0);
    return true;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  const Eigen::VectorXd ev = es.eigenvalues();
  if (ev.minCoeff() <= ev.maxCoeff() * rel_tol || ev.maxCoeff() <= 0) return false;
  *inv = es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  return true;
}

}  // namespace fgc::calib
