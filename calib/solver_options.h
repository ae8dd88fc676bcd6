#pragma once
// Ceres settings shared by the bench fit (identify.cpp) and the walking fit
// (walk_fit.cpp): small dense problems (tens of parameters, hundreds of rows).

#include <ceres/ceres.h>

namespace fgc::calib {

// Levenberg-Marquardt with dense QR, one thread, silent; the tolerances come from
// the caller's Options (a gradient tolerance of 1e-14 leaves the stop to them).
inline ceres::Solver::Options SmallDenseSolverOptions(int max_iterations, double function_tolerance,
                                                      double parameter_tolerance) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = function_tolerance;
  so.parameter_tolerance = parameter_tolerance;
  so.gradient_tolerance = 1e-14;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  return so;
}

}  // namespace fgc::calib
