// Stiffness from walking logs (calib/walk_fit.h): the model curve against
// fgc::SimulateGait, its exact bin averages, the fit's Jacobian against
// independent finite differences, recovery of a synthetic walking log with
// ground truth (issue 17 item 4), priors, validation mode, and the bundled
// real log's diagnosis.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "calib_test_helpers.h"
#include "fgc/analysis/attitude.h"
#include "fgc/calib/walk_fit.h"
#include "fgc/compensator.h"
#include "fgc/simulate.h"
#include "fgc/util/units.h"

namespace fgc::calib {
namespace {

using testing::Ef1;

Gait MakeGait(const model::RobotModel& robot, double period_s) {
  GaitOptions o;
  o.period_s = period_s;
  std::vector<std::string> names;
  for (const auto& l : robot.legs) names.push_back(l.name);
  return util::ValueOrThrow(Gait::Create(o, names, NominalFeet(robot)));
}

analysis::PhaseAttitude Fold(const analysis::ImuLog& log, double period_s, bool zero_rest = true,
                             int bins = 64) {
  analysis::AttitudeOptions ao;
  ao.period_s = period_s;
  ao.zero_rest = zero_rest;
  const analysis::AttitudeSummary s = util::ValueOrThrow(analysis::AnalyseAttitude(log, ao));
  analysis::PhaseFoldOptions po;
  po.bins = bins;
  return util::ValueOrThrow(analysis::FoldAttitude(s, po));
}

// EF-I with the link EI scaled per link (factors for link1, link2, link3).
model::RobotModel ScaledLinks(model::RobotModel r, double f1, double f2, double f3) {
  const double f[3] = {f1, f2, f3};
  for (auto& leg : r.legs)
    for (int k = 0; k < 3; ++k) {
      leg.links[k].k_x_N_per_m *= f[k];
      leg.links[k].k_z_N_per_m *= f[k];
    }
  return r;
}

const ParameterEstimate& Param(const WalkFitResult& r, const std::string& name) {
  for (const ParameterEstimate& p : r.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no parameter " + name);
}

TEST(WalkModel, MatchesSimulateGaitAtItsTicks) {
  const model::RobotModel robot = Ef1();
  const Gait gait = MakeGait(robot, 8.0);
  const WalkModel wm = util::ValueOrThrow(WalkModel::Create(robot, gait));
  SimulationOptions so;
  const SimulationResult sim = util::ValueOrThrow(SimulateGait(robot, gait, so));
  for (int k = 0; k < 2; ++k) {
    const AttitudeCurve c = util::ValueOrThrow(wm.Predict(robot, k == 1));
    double worst = 0;
    for (const SimulationRow& row : sim.rows)
      worst = std::max(worst, (c.At(row.t_s) - row.rpy_rad[k]).cwiseAbs().maxCoeff());
    // Knots every <= 0.25 s, linear in between: the stance feet move 3 mm/s.
    EXPECT_LT(worst / util::kRadPerDeg, 0.01) << (k ? "FGC" : "No FGC");
    // Phase starts are knots: exact.
    for (const GaitPhase& ph : gait.phases()) {
      const int tick = static_cast<int>(std::lround(ph.start_s / so.tick_s));
      EXPECT_NEAR((c.At(ph.start_s) - sim.rows[tick].rpy_rad[k]).norm(), 0.0, 1e-9);
    }
    // The binned peak-to-peak is the simulate p2p smoothed over 0.125 s bins.
    EXPECT_NEAR(c.BinnedPeakToPeak(64)[0], sim.roll_p2p_rad[k], 0.05 * sim.roll_p2p_rad[k]);
  }
}

TEST(AttitudeCurve, MeanIsTheExactIntegralAlsoAcrossTheCycleEnd) {
  const model::RobotModel robot = Ef1();
  const WalkModel wm = util::ValueOrThrow(WalkModel::Create(robot, MakeGait(robot, 8.0)));
  const AttitudeCurve c = util::ValueOrThrow(wm.Predict(robot, false));
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{
           {0.1, 0.3}, {1.4, 1.6}, {-0.2, 0.2}, {7.9, 8.3}, {3.0, 12.5}}) {
    const int n = 200000;
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) acc += c.At(a + (b - a) * (i + 0.5) / n);
    acc /= n;
    EXPECT_NEAR((c.Mean(a, b) - acc).cwiseAbs().maxCoeff() / util::kRadPerDeg, 0.0, 2e-4)
        << a << ".." << b;
  }
}

TEST(WalkFit, JacobianMatchesIndependentFiniteDifferences) {
  const model::RobotModel robot = ScaledLinks(Ef1(), 0.9, 1.1, 1.0);
  const Gait gait = MakeGait(robot, 8.0);
  const WalkModel wm = util::ValueOrThrow(WalkModel::Create(robot, gait, {}, nullptr));
  std::vector<WalkLog> logs;
  for (int k = 0; k < 2; ++k) {
    SyntheticWalkOptions so;
    so.fgc = k == 1;
    so.cycles = 2;
    so.seed = 11 + k;
    WalkLog l;
    l.name = k ? "fgc.csv" : "nofgc.csv";
    l.fgc = so.fgc;
    l.phases = Fold(util::ValueOrThrow(SimulateWalkingLog(wm, robot, so)), 8.0, true, 24);
    logs.push_back(l);
  }
  WalkFitOptions opt;
  opt.fit_yaw = true;  // every nuisance column: off roll/pitch/yaw, shift, drift; then psi
  const std::vector<double> nu = {0.01,  -0.02, 0.005, 0.31,  1e-4,   // log 0
                                  -0.01, 0.015, 0.0,   -0.27, -2e-4,  // log 1
                                  0.35};                              // mount yaw
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  ASSERT_TRUE(detail::WalkResiduals(robot, wm, logs, opt, nu, &r, &J).ok());
  const std::vector<StiffnessParameter> params =
      MakeStiffnessParameters(robot, ParameterScope::kShared);
  const int P = static_cast<int>(params.size());
  ASSERT_EQ(J.cols(), P + static_cast<int>(nu.size()));
  auto residuals = [&](const model::RobotModel& rob, const std::vector<double>& n) {
    Eigen::VectorXd out;
    EXPECT_TRUE(detail::WalkResiduals(rob, wm, logs, opt, n, &out).ok());
    return out;
  };
  // Stiffness: an independent central step of 0.01 in log (the fit's is 1e-3).
  for (int i = 0; i < P; ++i) {
    model::RobotModel plus = robot, minus = robot;
    const double v = ParameterValue(robot, params[i]);
    SetParameterValue(params[i], v * std::exp(0.01), &plus);
    SetParameterValue(params[i], v * std::exp(-0.01), &minus);
    const Eigen::VectorXd fd = (residuals(plus, nu) - residuals(minus, nu)) / 0.02;
    EXPECT_LE((fd - J.col(i)).norm(), 2e-3 * J.col(i).norm() + 1e-6) << params[i].name;
  }
  // Nuisance: analytic columns against central differences.
  for (std::size_t k = 0; k < nu.size(); ++k) {
    const double h = 1e-6;
    std::vector<double> p = nu, m = nu;
    p[k] += h;
    m[k] -= h;
    const Eigen::VectorXd fd = (residuals(robot, p) - residuals(robot, m)) / (2 * h);
    EXPECT_LE((fd - J.col(P + k)).norm(), 1e-4 * J.col(P + k).norm() + 1e-6) << "nuisance " << k;
  }
}

// Issue 17 item 4: a simulated walking log (known stiffness, IMU noise, mounting offset
// and yaw, phase shift) is fitted back from another start; the fitted combinations and the
// nuisance parameters hold the truth within their 95 % intervals.
TEST(WalkFit, RecoversSyntheticTruthWithinIntervals) {
  const model::RobotModel start = Ef1();
  const model::RobotModel truth = ScaledLinks(start, 0.8, 1.25, 1.0);
  const Gait gait = MakeGait(start, 8.0);
  const WalkModel wm = util::ValueOrThrow(WalkModel::Create(start, gait));
  SyntheticWalkOptions so;
  so.cycles = 4;
  so.noise_rad = 0.2 * util::kRadPerDeg;  // bin sem ~0.03 deg, above the 0.02 deg sigma floor
  so.mount_roll_rad = 0.8 * util::kRadPerDeg;
  so.mount_pitch_rad = -0.5 * util::kRadPerDeg;
  so.mount_yaw_rad = 20.0 * util::kRadPerDeg;
  so.start_phase_s = 0.3;
  so.seed = 1;
  SyntheticWalkTruth info;
  const analysis::ImuLog log = util::ValueOrThrow(SimulateWalkingLog(wm, truth, so, &info));
  WalkLog wl;
  wl.name = "synthetic.csv";
  wl.phases = Fold(log, 8.0, /*zero_rest=*/false);  // the mounting offset stays in the log
  ASSERT_EQ(wl.phases.cycles, 4);
  WalkFitOptions opt;
  opt.fit_mount_yaw = true;
  const WalkFitResult r = util::ValueOrThrow(FitWalk(start, wm, {wl}, opt, nullptr, &truth));
  EXPECT_TRUE(r.summary.converged) << r.summary.message;
  EXPECT_TRUE(r.fit_quality.ok) << r.fit_quality.diagnosis;
  EXPECT_LT(r.fit_quality.chi2_per_dof, 2.0);
  ASSERT_GE(r.summary.fitted_stiffness_directions, 1);
  int fitted = 0;
  for (const StiffnessCombination& c : r.combinations) {
    if (!c.fitted) continue;
    ++fitted;
    ASSERT_TRUE(c.has_truth);
    EXPECT_TRUE(c.identifiable);
    EXPECT_LE(std::abs(c.shift_log - c.truth_shift_log), 1.96 * c.shift_log_std)
        << "combination " << c.components[0].first << ": fitted " << c.shift_log << " +- "
        << c.shift_log_std << ", truth " << c.truth_shift_log;
  }
  EXPECT_EQ(fitted, r.summary.fitted_stiffness_directions);
  if (std::getenv("FGC_TEST_VERBOSE")) {
    for (const StiffnessCombination& c : r.combinations)
      std::cout << "sv " << c.singular_value << " log_std " << c.log_std << " fitted " << c.fitted
                << " shift " << c.shift_log << " +- " << c.shift_log_std << " truth "
                << c.truth_shift_log << " main " << c.components[0].first << "\n";
    for (const ParameterEstimate& p : r.parameters)
      std::cout << p.name << " " << p.value << " [" << p.ci95_low << ", " << p.ci95_high << "]\n";
    std::cout << r.summary.BriefReport() << " chi2/dof " << r.fit_quality.chi2_per_dof
              << " truth phase shift " << info.PhaseShift(wl.phases.onset_s, wl.phases.cycles)
              << " onset " << wl.phases.onset_s << "\n";
    for (int k = 0; k < 3; ++k) {
      for (int q = 0; q < 3; ++q)
        std::cout << r.combinations[k].components[q].second << "*"
                  << r.combinations[k].components[q].first << " ";
      std::cout << "\n";
    }
  }
  auto within = [&](const std::string& name, double truth_value) {
    const ParameterEstimate& p = Param(r, name);
    EXPECT_FALSE(p.fixed) << name;
    EXPECT_TRUE(truth_value >= p.ci95_low && truth_value <= p.ci95_high)
        << name << ": " << p.value << " [" << p.ci95_low << ", " << p.ci95_high << "] " << p.unit
        << ", truth " << truth_value;
  };
  within("synthetic.csv.roll_offset", 0.8);
  within("synthetic.csv.pitch_offset", -0.5);
  within("synthetic.csv.phase_shift", info.PhaseShift(wl.phases.onset_s, wl.phases.cycles));
  within("imu_mount_yaw", 20.0);
  // Joints (3e4 N m/rad) are invisible; the largest direction is a link combination.
  EXPECT_LT(std::abs(r.combinations[0].components[0].second), 1.0 + 1e-12);
  EXPECT_EQ(r.combinations.back().components[0].first.find("link"), std::string::npos);
  // The model explains the log to its noise: phase rms ~ the bin sigma.
  EXPECT_LT(r.phase_rms_rad[0] / util::kRadPerDeg, 0.1);
}

TEST(WalkFit, FgcLogWithRestZeroingHasZeroOffsetsAndPriorPinsEveryParameter) {
  const model::RobotModel truth = ScaledLinks(Ef1(), 0.9, 1.0, 1.1);
  const model::RobotModel nominal = Ef1();
  const Gait gait = MakeGait(nominal, 8.0);
  // The controller's FGC table comes from the nominal robot; the robot is the truth.
  const WalkModel wm = util::ValueOrThrow(WalkModel::Create(nominal, gait, {}, &nominal));
  SyntheticWalkOptions so;
  so.fgc = true;
  so.cycles = 3;
  so.mount_roll_rad = 1.0 * util::kRadPerDeg;  // cancels in the rest zeroing
  so.seed = 5;
  SyntheticWalkTruth info;
  WalkLog wl;
  wl.name = "fgc.csv";
  wl.fgc = true;
  wl.phases = Fold(util::ValueOrThrow(SimulateWalkingLog(wm, truth, so, &info)), 8.0);
  WalkPrior prior;
  prior.robot = truth;  // a bench fit that got it right, 2 % per parameter
  for (const StiffnessParameter& p : MakeStiffnessParameters(truth, ParameterScope::kShared))
    prior.std_log[p.name] = 0.02;
  prior.source = "bench";
  const WalkFitResult r =
      util::ValueOrThrow(FitWalk(nominal, wm, {wl}, WalkFitOptions{}, &prior, &truth));
  EXPECT_TRUE(r.summary.prior);
  EXPECT_EQ(r.summary.fitted_stiffness_directions, 9);
  EXPECT_TRUE(r.fit_quality.ok) << r.fit_quality.diagnosis;
  for (const ParameterEstimate& p : r.parameters) {
    if (p.unit == "N m^2" || p.unit == "N m/rad") {
      EXPECT_TRUE(p.has_prior) << p.name;
      ASSERT_TRUE(p.truth.has_value());
      EXPECT_TRUE(*p.truth >= p.ci95_low && *p.truth <= p.ci95_high) << p.name;
    }
  }
  const ParameterEstimate& roll = Param(r, "fgc.csv.roll_offset");
  EXPECT_TRUE(0.0 >= roll.ci95_low && 0.0 <= roll.ci95_high) << roll.value << " +- " << roll.std;
}

TEST(WalkFit, ValidationModeHoldsStiffnessAndZeroNuisanceFitsNothing) {
  const model::RobotModel robot = Ef1();
  const Gait gait = MakeGait(robot, 8.0);
  const WalkModel wm = util::ValueOrThrow(WalkModel::Create(robot, gait));
  SyntheticWalkOptions so;
  so.cycles = 2;
  so.start_phase_s = 0.0;
  WalkLog wl;
  wl.name = "s.csv";
  wl.phases = Fold(util::ValueOrThrow(SimulateWalkingLog(wm, robot, so)), 8.0, true, 32);
  WalkFitOptions opt;
  opt.fit_stiffness = false;
  opt.fit_offsets = false;
  opt.fit_phase_shift = false;
  const WalkFitResult r = util::ValueOrThrow(FitWalk(robot, wm, {wl}, opt));
  EXPECT_EQ(r.summary.iterations, 0);
  EXPECT_TRUE(r.summary.converged);
  for (const ParameterEstimate& p : r.parameters) EXPECT_TRUE(p.fixed) << p.name;
  ASSERT_EQ(r.logs.size(), 1u);
  // Same robot, no nuisance in the log (the onset is gait time 0 to within a sample).
  EXPECT_LT(r.logs[0].phase_rms_rad[0] / util::kRadPerDeg, 0.2);
  EXPECT_NEAR((r.logs[0].predicted_p2p_rad - r.logs[0].measured_p2p_rad)[0] / util::kRadPerDeg, 0.0,
              0.1);
}

TEST(WalkFit, BundledNoFgcLogNeedsTheMountYawAndSaysSo) {
  const model::RobotModel robot = Ef1();
  const Gait gait = MakeGait(robot, 8.04);
  const WalkModel wm = util::ValueOrThrow(WalkModel::Create(robot, gait));
  WalkLog wl;
  wl.name = "XYZ_no_1.csv";
  wl.phases = Fold(util::ValueOrThrow(analysis::ReadImuLog(std::string(FGC_TEST_DATA_DIR) +
                                                           "/samples/imu/XYZ_no_1.csv")),
                   8.04);
  const WalkFitResult plain = util::ValueOrThrow(FitWalk(robot, wm, {wl}, WalkFitOptions{}));
  EXPECT_FALSE(plain.fit_quality.ok);
  EXPECT_NE(plain.fit_quality.diagnosis.find("phase pattern itself differs"), std::string::npos)
      << plain.fit_quality.diagnosis;
  WalkFitOptions opt;
  opt.fit_mount_yaw = true;
  const WalkFitResult turned = util::ValueOrThrow(FitWalk(robot, wm, {wl}, opt));
  // The sensor's x axis along the body's -y explains the roll/pitch pattern (docs/calibration.md).
  EXPECT_LT(turned.fit_quality.chi2_per_dof, 0.1 * plain.fit_quality.chi2_per_dof);
  EXPECT_NEAR(std::remainder(Param(turned, "imu_mount_yaw").value + 90.0, 360.0), 0.0, 10.0);
  EXPECT_GT(turned.logs[0].correlation[0], 0.9);
  EXPECT_GT(turned.logs[0].correlation[1], 0.9);
}

}  // namespace
}  // namespace fgc::calib
