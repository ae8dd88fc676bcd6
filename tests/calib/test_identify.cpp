// Stiffness identification: residual derivatives vs finite differences, the
// small-load (linear compliance) limit of the prediction, recovery of the
// EF-I stiffness from simulated measurements, honest covariance, robust loss,
// identifiability flags for the (rigid) joints.
#include <gtest/gtest.h>

#include <iostream>

#include <memory>

#include "calib_test_helpers.h"
#include "fgc/calib/identify.h"
#include "fgc/model/leg_kinematics.h"

namespace fgc::calib {
namespace {

using testing::Ef1;
using testing::MakeCases;
using testing::Simulate;
using testing::WithLinkK;

// d r / d log(theta) from the Jets vs central differences of the double residual.
TEST(BenchResidual, JacobianMatchesFiniteDifferences) {
  model::RobotModel robot = Ef1();
  Experiment ex = MakeCases(robot, 6);
  Simulate(robot, 0.0, 1, &ex);
  for (const BenchCase& c : ex.cases) {
    BenchCase cc = c;
    cc.measured_displacement_m += Eigen::Vector3d(1e-4, -2e-4, 3e-4);
    std::unique_ptr<ceres::CostFunction> cost(
        MakeBenchCaseCost(WithLinkK(robot, 400), cc, Eigen::Matrix3d::Identity() * 1e4));
    const int n = 9;
    std::vector<double> x(n);
    const model::LegModel& leg = robot.legs[c.leg_index];
    for (int i = 0; i < 6; ++i)
      x[i] = std::log((i % 2 ? leg.links[i / 2].EI_z_Nm2() : leg.links[i / 2].EI_x_Nm2()) * 0.8);
    for (int j = 0; j < 3; ++j)
      x[6 + j] = std::log(300.0);  // soft joints so their columns are not ~0
    std::vector<const double*> pv(n);
    std::vector<std::vector<double>> jac(n, std::vector<double>(3));
    std::vector<double*> jp(n);
    for (int i = 0; i < n; ++i) {
      pv[i] = &x[i];
      jp[i] = jac[i].data();
    }
    double r[3];
    ASSERT_TRUE(cost->Evaluate(pv.data(), r, jp.data()));
    for (int i = 0; i < n; ++i) {
      const double h = 1e-5;
      std::vector<double> xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      std::vector<const double*> pp(n), pm(n);
      for (int k = 0; k < n; ++k) {
        pp[k] = &xp[k];
        pm[k] = &xm[k];
      }
      double rp[3], rm[3];
      ASSERT_TRUE(cost->Evaluate(pp.data(), rp, nullptr));
      ASSERT_TRUE(cost->Evaluate(pm.data(), rm, nullptr));
      for (int k = 0; k < 3; ++k) {
        const double fd = (rp[k] - rm[k]) / (2 * h);
        EXPECT_NEAR(jac[i][k], fd, 1e-6 * (1.0 + std::abs(fd)))
            << c.name << " param " << i << " row " << k;
      }
    }
  }
}

// Small loads: the forward statics must reduce to the linear compliance
// C = J_omega K_omega^-1 J_omega^T + J_q K_q^-1 J_q^T at the rigid configuration
// (computed here from the model's Jacobians, independently of the Newton solve).
TEST(BenchPrediction, SmallLoadMatchesLinearCompliance) {
  model::RobotModel robot = Ef1();
  Experiment ex = MakeCases(robot, 6);
  for (BenchCase& c : ex.cases) {
    c.force_N *= 1e-4;
    const model::LegModel& leg = robot.legs[c.leg_index];
    model::LegJacobians jac;
    model::ComputeLegJacobians(leg, robot.bending, c.q_cmd_rad.data(), nullptr, &jac);
    Eigen::VectorXd kw(6), kq(3);
    for (int i = 0; i < 3; ++i) {
      kw[2 * i] = leg.links[i].k_x_N_per_m;
      kw[2 * i + 1] = leg.links[i].k_z_N_per_m;
      kq[i] = leg.joints[i].stiffness_Nm_per_rad;
    }
    const Eigen::Matrix3d C =
        jac.J_omega * kw.cwiseInverse().asDiagonal() * jac.J_omega.transpose() +
        jac.J_q * kq.cwiseInverse().asDiagonal() * jac.J_q.transpose();
    BenchPrediction p = util::ValueOrThrow(PredictBenchCase(robot, c));
    const Eigen::Vector3d lin = C * c.force_N;
    EXPECT_LT((p.displacement_m - lin).norm(), 1e-3 * lin.norm()) << c.name;
  }
}

TEST(Identify, RecoversTruthFromExactMeasurements) {
  model::RobotModel truth = Ef1();
  Experiment ex = MakeCases(truth, 18);
  Simulate(truth, 0.0, 1, &ex);
  IdentifyResult r = util::ValueOrThrow(Identify(WithLinkK(truth, 500), ex, {}, &truth));
  EXPECT_TRUE(r.summary.converged) << r.summary.BriefReport();
  for (const ParameterEstimate& p : r.parameters) {
    ASSERT_TRUE(p.truth.has_value());
    if (p.fixed) {
      EXPECT_EQ(p.unit, "N m/rad");
      EXPECT_FALSE(p.identifiable) << p.name;  // 3e4 N m/rad joints: micrometres of motion
      EXPECT_GT(p.data_rel_std, 1.0) << p.name;
      continue;
    }
    EXPECT_TRUE(p.identifiable) << p.name;
    EXPECT_NEAR(p.value / *p.truth, 1.0, 1e-6) << p.name;
  }
  // The fitted robot carries the fitted tip stiffness on all legs (shared scope):
  // EF-I link1 k_x = 218.6 N/m (docs/ef1-facts.md §3).
  for (const auto& leg : r.fitted.legs) EXPECT_NEAR(leg.links[0].k_x_N_per_m, 218.6, 1e-3);
  bool warned = false;
  for (const std::string& w : r.warnings) warned |= w.find("UNIDENTIFIABLE") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(Identify, NoisyFitIsWithinItsIntervalsAndChi2IsSane) {
  model::RobotModel truth = Ef1();
  int covered = 0, total = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Experiment ex = MakeCases(truth, 24);
    Simulate(truth, 0.02, seed, &ex);
    IdentifyResult r = util::ValueOrThrow(Identify(WithLinkK(truth, 500), ex, {}, &truth));
    // chi2 of 72 residuals - 6 parameters with correct sigma: mean 66, sd ~11.5.
    EXPECT_GT(r.summary.chi2, 30.0);
    EXPECT_LT(r.summary.chi2, 120.0);
    for (const ParameterEstimate& p : r.parameters) {
      if (p.fixed) continue;
      ++total;
      covered += (*p.truth >= p.ci95_low && *p.truth <= p.ci95_high) ? 1 : 0;
      EXPECT_LT(std::abs(std::log(p.value / *p.truth)), 5 * p.std_log) << p.name;
      EXPECT_LT(p.std_log, 0.05) << p.name;
      // The interval is the documented one (docs/calibration.md): exp(log v -+ 1.96
      // std_log) on the log scale (1.96: the normal 97.5 % quantile); std = v std_log.
      EXPECT_NEAR(p.ci95_low / p.value, std::exp(-1.96 * p.std_log), 1e-12) << p.name;
      EXPECT_NEAR(p.ci95_high / p.value, std::exp(1.96 * p.std_log), 1e-12) << p.name;
      EXPECT_NEAR(p.std / p.value, p.std_log, 1e-12) << p.name;
    }
    // Correlation matrix: unit diagonal, symmetric.
    for (int a = 0; a < r.correlation.rows(); ++a) {
      EXPECT_NEAR(r.correlation(a, a), 1.0, 1e-9);
      for (int b = 0; b < a; ++b) EXPECT_NEAR(r.correlation(a, b), r.correlation(b, a), 1e-12);
    }
  }
  // 30 parameter-runs at 95 %: at least 24 should be covered (P(fail) < 1e-3).
  EXPECT_GE(covered, 24) << covered << "/" << total;
}

TEST(Identify, HuberLossResistsAnOutlierCase) {
  model::RobotModel truth = Ef1();
  Experiment ex = MakeCases(truth, 24);
  Simulate(truth, 0.02, 7, &ex);
  ex.cases[3].measured_displacement_m += Eigen::Vector3d(0.0, 3e-3, -3e-3);  // a slipped string
  IdentifyOptions huber;
  huber.loss_scale_mm = 0.1;
  IdentifyOptions plain;
  plain.loss = RobustLoss::kNone;
  IdentifyResult rh = util::ValueOrThrow(Identify(WithLinkK(truth, 500), ex, huber, &truth));
  IdentifyResult rn = util::ValueOrThrow(Identify(WithLinkK(truth, 500), ex, plain, &truth));
  double worst_h = 0, worst_n = 0;
  for (std::size_t i = 0; i < rh.parameters.size(); ++i) {
    if (rh.parameters[i].fixed) continue;
    worst_h = std::max(worst_h, std::abs(rh.parameters[i].value / *rh.parameters[i].truth - 1));
    worst_n = std::max(worst_n, std::abs(rn.parameters[i].value / *rn.parameters[i].truth - 1));
  }
  EXPECT_LT(worst_h, 0.5 * worst_n) << "huber " << worst_h << " plain " << worst_n;
  // Absolute: the Huber fit stays within what the noise allows. The same data
  // without the outlier, fitted the same way, gives each parameter's noise-only
  // std (rc). Huber still lets the outlier case pull with a bounded force: its
  // residual counts as if it were loss_scale = 0.1 mm = 5 sigma off, one case of
  // 24, so the estimate lies within 6 noise-only std of the truth (measured:
  // up to 4.8, link1.EI_x), and its worst error below 3 % (measured 1.9 %; the
  // plain fit's is 24 %).
  Experiment clean = MakeCases(truth, 24);
  Simulate(truth, 0.02, 7, &clean);
  IdentifyResult rc = util::ValueOrThrow(Identify(WithLinkK(truth, 500), clean, huber, &truth));
  for (std::size_t i = 0; i < rh.parameters.size(); ++i) {
    const ParameterEstimate& p = rh.parameters[i];
    if (p.fixed) continue;
    ASSERT_EQ(rc.parameters[i].name, p.name);
    std::cout << p.name << " huber " << std::log(p.value / *p.truth) << " clean std_log "
              << rc.parameters[i].std_log << "\n";
    EXPECT_LT(std::abs(std::log(p.value / *p.truth)), 6 * rc.parameters[i].std_log) << p.name;
  }
  EXPECT_LT(worst_h, 0.03) << "huber " << worst_h;
  std::cout << "huber worst " << worst_h << " plain worst " << worst_n << "\n";
}

TEST(Identify, PerLegScopeFlagsUntestedLegs) {
  model::RobotModel truth = Ef1();
  Experiment ex = MakeCases(truth, 12);
  Simulate(truth, 0.0, 1, &ex);
  IdentifyOptions o;
  o.scope = ParameterScope::kPerLeg;
  IdentifyResult r = util::ValueOrThrow(Identify(WithLinkK(truth, 500), ex, o, &truth));
  for (const ParameterEstimate& p : r.parameters) {
    const bool lf = p.name.rfind("LF.", 0) == 0;
    const bool link = p.unit == "N m^2";
    EXPECT_EQ(p.identifiable, lf && link) << p.name;
    if (!lf) {
      EXPECT_DOUBLE_EQ(p.value, p.initial) << p.name;  // untouched
    }
  }
  // RF kept the start stiffness, LF got the truth.
  EXPECT_NEAR(r.fitted.legs[truth.LegIndex("LF")].links[1].k_z_N_per_m, 516.2, 1e-3);
  EXPECT_NEAR(r.fitted.legs[truth.LegIndex("RF")].links[1].k_z_N_per_m, 500.0, 1e-9);
}

TEST(Identify, FittingJointsIsReportedUnidentifiable) {
  model::RobotModel truth = Ef1();
  Experiment ex = MakeCases(truth, 18);
  Simulate(truth, 0.02, 3, &ex);
  IdentifyOptions o;
  o.joints = JointTreatment::kFit;  // with the default wide prior
  IdentifyResult r = util::ValueOrThrow(Identify(WithLinkK(truth, 500), ex, o, &truth));
  for (const ParameterEstimate& p : r.parameters) {
    if (p.unit == "N m/rad") {
      EXPECT_FALSE(p.fixed);
      EXPECT_FALSE(p.identifiable) << p.name;
      EXPECT_GT(p.data_rel_std, 1.0);
    } else {
      EXPECT_TRUE(p.identifiable) << p.name;
      EXPECT_NEAR(p.value / *p.truth, 1.0, 0.05) << p.name;
    }
  }
}

TEST(Identify, RejectsUnmeasuredCases) {
  model::RobotModel truth = Ef1();
  Experiment ex = MakeCases(truth, 6);
  util::Expected<IdentifyResult> r = Identify(truth, ex);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("no measured displacement"), std::string::npos);
}

}  // namespace
}  // namespace fgc::calib
