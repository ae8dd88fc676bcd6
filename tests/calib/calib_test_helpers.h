#pragma once
// Shared helpers of the calib tests: the EF-I robot, a deterministic set of
// bench cases, and simulated measurements (model forward statics of the true
// robot plus seeded Gaussian noise).
#include <random>
#include <string>

#include "fgc/calib/bench_prediction.h"
#include "fgc/calib/experiment.h"
#include "fgc/model/robot_model.h"

namespace fgc::calib::testing {

inline model::RobotModel Ef1() {
  return util::ValueOrThrow(model::LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml"));
}

// The truth with every link's tip stiffness replaced by k (an uninformed start).
inline model::RobotModel WithLinkK(model::RobotModel r, double k) {
  for (auto& leg : r.legs)
    for (auto& l : leg.links) l.k_x_N_per_m = l.k_z_N_per_m = k;
  return r;
}

// n cases on leg LF: configurations on a deterministic spread, 1 N loads along
// the six body axes in turn.
inline Experiment MakeCases(const model::RobotModel& robot, int n, const std::string& leg = "LF") {
  Experiment ex;
  ex.source_path = "test";
  ex.default_sigma_mm = 0.02;
  const int li = util::ValueOrThrow(robot.RequireLeg(leg));
  for (int k = 0; k < n; ++k) {
    BenchCase c;
    c.name = "c" + std::to_string(k);
    c.leg = leg;
    c.leg_index = li;
    c.q_cmd_rad = Eigen::Vector3d(0.35 * std::sin(1.3 * k), 0.4 * std::cos(0.7 * k + 0.3),
                                  0.45 * std::sin(0.9 * k + 1.0));
    const int axis = k % 3, sign = (k / 3) % 2 ? -1 : 1;
    c.force_N = sign * Eigen::Vector3d::Unit(axis);
    ex.cases.push_back(c);
  }
  return ex;
}

// Fills the measurements with truth predictions + N(0, sigma_mm) noise per axis.
inline void Simulate(const model::RobotModel& truth, double sigma_mm, unsigned seed,
                     Experiment* ex) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, sigma_mm * 1e-3);
  for (BenchCase& c : ex->cases) {
    BenchPrediction p = util::ValueOrThrow(PredictBenchCase(truth, c));
    c.measured_displacement_m = p.displacement_m + Eigen::Vector3d(n(rng), n(rng), n(rng));
    c.has_measurement = true;
  }
  ex->default_sigma_mm = sigma_mm > 0 ? sigma_mm : 0.02;
}

}  // namespace fgc::calib::testing
