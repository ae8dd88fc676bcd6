// Soft hobby servos (1-10 N m/rad): the foot rotation rows, the linear
// compliance start, --joints auto, and the fit-quality verdict. The truth is
// data/robots/soft_servo_example.yaml; the fit starts from EF-I's file (rigid
// 3e4 N m/rad servos, other link stiffness).
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "calib_test_helpers.h"
#include "fgc/calib/identify.h"
#include "fgc/model/leg_kinematics.h"
#include "fgc/util/units.h"

namespace fgc::calib {
namespace {

using testing::Ef1;

model::RobotModel SoftServo() {
  return util::ValueOrThrow(
      model::LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/soft_servo_example.yaml"));
}

// n random bench cases on LF: joints within +-0.5 rad of nominal, hung masses
// of 20-60 g in random directions.
Experiment RandomCases(const model::RobotModel& robot, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> q(-0.5, 0.5), m(0.02, 0.06);
  std::normal_distribution<double> g(0.0, 1.0);
  Experiment ex;
  ex.source_path = "soft";
  const int li = *robot.RequireLeg("LF");
  for (int k = 0; k < n; ++k) {
    BenchCase c;
    c.name = "r" + std::to_string(k);
    c.leg = "LF";
    c.leg_index = li;
    c.q_cmd_rad = Eigen::Vector3d(q(rng), q(rng), q(rng));
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    c.mass_kg = m(rng);
    c.force_N = c.mass_kg * 9.81 * d.normalized();
    ex.cases.push_back(c);
  }
  return ex;
}

// Truth predictions + Gaussian noise; rotation rows when sigma_deg > 0.
void Measure(const model::RobotModel& truth, double sigma_mm, double sigma_deg, unsigned seed,
             Experiment* ex) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const double sd = sigma_deg * util::kRadPerDeg;
  for (BenchCase& c : ex->cases) {
    BenchPrediction p = util::ValueOrThrow(PredictBenchCase(truth, c));
    c.measured_displacement_m =
        p.displacement_m + sigma_mm * 1e-3 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    c.has_measurement = true;
    if (sigma_deg > 0) {
      c.has_rotation = true;
      c.measured_rotation_rad = p.rotation_rad + sd * Eigen::Vector3d(n(rng), n(rng), n(rng));
    }
  }
  ex->default_sigma_mm = sigma_mm;
  ex->default_sigma_deg = sigma_deg > 0 ? sigma_deg : 0.02;
}

// The angular Jacobian of the tip frame against central differences of the
// templated FK rotation (an independent path: matrix products, no twists).
TEST(FootRotation, AngularJacobianMatchesFiniteDifferences) {
  const model::RobotModel r = SoftServo();
  for (model::BendingModel b :
       {model::BendingModel::kPaperAtan, model::BendingModel::kEulerBernoulli}) {
    for (int li = 0; li < r.num_legs(); ++li) {
      const model::LegModel& leg = r.legs[li];
      double q[3] = {0.3, -0.2, 0.4}, w[6] = {1e-3, -2e-3, 1.5e-3, 0.5e-3, -1e-3, 2e-3};
      model::LegDerivatives d;
      model::ComputeLegDerivatives(leg, b, q, w, nullptr, &d);
      const Eigen::Matrix3d R0 = model::BodyFootRotation<double>(leg, b, q, w);
      EXPECT_LT((d.body_R_foot - R0).norm(), 1e-12);
      for (int v = 0; v < 9; ++v) {
        const double h = 1e-6;
        double qp[3], qm[3], wp[6], wm[6];
        std::copy(q, q + 3, qp), std::copy(q, q + 3, qm), std::copy(w, w + 6, wp),
            std::copy(w, w + 6, wm);
        if (v < 6)
          wp[v] += h, wm[v] -= h;
        else
          qp[v - 6] += h, qm[v - 6] -= h;
        const Eigen::Matrix3d Rp = model::BodyFootRotation<double>(leg, b, qp, wp);
        const Eigen::Matrix3d Rm = model::BodyFootRotation<double>(leg, b, qm, wm);
        const Eigen::Vector3d fd =
            RotationVector<double>(Eigen::Matrix3d(Rp * Rm.transpose())) / (2 * h);
        EXPECT_LT((fd - d.J_rot.col(v)).norm(), 1e-6 * std::max(1.0, fd.norm()))
            << leg.name << " variable " << v;
      }
    }
  }
}

// A rotation about one axis by a known angle comes out as that rotation vector.
TEST(FootRotation, RotationVectorOfKnownRotations) {
  for (double angle : {0.0, 1e-9, 0.01, 0.7}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    EXPECT_LT((RotationVector<double>(R) - angle * axis).norm(), 1e-12);
  }
}

// The 6-row residual's Jet derivatives against central differences.
TEST(FootRotation, SixRowResidualJacobianMatchesFiniteDifferences) {
  const model::RobotModel truth = SoftServo();
  Experiment ex = RandomCases(truth, 4, 3);
  Measure(truth, 0.01, 0.02, 4, &ex);
  const model::RobotModel start = Ef1();
  for (const BenchCase& c : ex.cases) {
    std::unique_ptr<ceres::CostFunction> cost(MakeBenchCaseCost(start, c, CaseWhitening(ex, c)));
    ASSERT_EQ(cost->num_residuals(), 6);
    const model::LegModel& leg = truth.legs[c.leg_index];
    std::vector<double> x(9);
    for (int i = 0; i < 6; ++i)
      x[i] = std::log(i % 2 ? leg.links[i / 2].EI_z_Nm2() : leg.links[i / 2].EI_x_Nm2()) + 0.1;
    for (int j = 0; j < 3; ++j) x[6 + j] = std::log(leg.joints[j].stiffness_Nm_per_rad) - 0.2;
    std::vector<const double*> pv(9);
    std::vector<std::vector<double>> jac(9, std::vector<double>(6));
    std::vector<double*> jp(9);
    for (int i = 0; i < 9; ++i) pv[i] = &x[i], jp[i] = jac[i].data();
    double r[6];
    ASSERT_TRUE(cost->Evaluate(pv.data(), r, jp.data()));
    for (int i = 0; i < 9; ++i) {
      const double h = 1e-5;
      std::vector<double> xp = x, xm = x;
      xp[i] += h, xm[i] -= h;
      std::vector<const double*> pp(9), pm(9);
      for (int k = 0; k < 9; ++k) pp[k] = &xp[k], pm[k] = &xm[k];
      double rp[6], rm[6];
      ASSERT_TRUE(cost->Evaluate(pp.data(), rp, nullptr));
      ASSERT_TRUE(cost->Evaluate(pm.data(), rm, nullptr));
      for (int k = 0; k < 6; ++k) {
        const double fd = (rp[k] - rm[k]) / (2 * h);
        EXPECT_NEAR(jac[i][k], fd, 1e-4 * std::max(1.0, std::abs(fd)))
            << c.name << " p" << i << " r" << k;
      }
    }
  }
}

// Small loads: the exact rotation prediction tends to J_rot C J^T F.
TEST(FootRotation, SmallLoadLimitIsTheVirtualJointFormula) {
  const model::RobotModel r = SoftServo();
  const model::LegModel& leg = r.legs[0];
  BenchCase c;
  c.name = "tiny";
  c.leg = leg.name;
  c.leg_index = 0;
  c.q_cmd_rad = Eigen::Vector3d(0.2, -0.3, 0.25);
  c.force_N = Eigen::Vector3d(0.3, -0.5, 0.8) * 1e-4;
  BenchPrediction p = util::ValueOrThrow(PredictBenchCase(r, c));
  model::LegDerivatives d;
  model::ComputeLegDerivatives(leg, r.bending, c.q_cmd_rad.data(), nullptr, nullptr, &d);
  Eigen::VectorXd compliance(9);
  for (int i = 0; i < 3; ++i) {
    compliance[2 * i] = 1.0 / leg.links[i].k_x_N_per_m;
    compliance[2 * i + 1] = 1.0 / leg.links[i].k_z_N_per_m;
    compliance[6 + i] = 1.0 / leg.joints[i].stiffness_Nm_per_rad;
  }
  const Eigen::VectorXd tau = d.J.transpose() * c.force_N;
  const Eigen::Vector3d rot = d.J_rot * compliance.cwiseProduct(tau);
  const Eigen::Vector3d disp = d.J * compliance.cwiseProduct(tau);
  EXPECT_LT((p.rotation_rad - rot).norm(), 1e-3 * rot.norm());
  EXPECT_LT((p.displacement_m - disp).norm(), 1e-3 * disp.norm());
}

std::map<std::string, const ParameterEstimate*> ByName(const IdentifyResult& r) {
  std::map<std::string, const ParameterEstimate*> m;
  for (const ParameterEstimate& p : r.parameters) m[p.name] = &p;
  return m;
}

// Default options, start from EF-I's file: all nine identifiable and within 3 %.
TEST(SoftServoFit, DefaultOptionsRecoverAllNineFromTheRigidFile) {
  const model::RobotModel truth = SoftServo();
  Experiment ex = RandomCases(truth, 30, 11);
  Measure(truth, 0.01, 0.02, 12, &ex);
  util::Expected<IdentifyResult> r = Identify(Ef1(), ex, IdentifyOptions{}, &truth);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->parameters.size(), 9u);
  for (const ParameterEstimate& p : r->parameters) {
    EXPECT_TRUE(p.identifiable) << p.name << " rel std " << p.data_rel_std;
    EXPECT_FALSE(p.fixed) << p.name;
    EXPECT_LT(std::abs(p.value / *p.truth - 1.0), 0.03)
        << p.name << " " << p.value << " vs " << *p.truth;
  }
  EXPECT_TRUE(r->fit_quality.ok) << r->fit_quality.chi2_per_dof;
  EXPECT_LT(r->fit_quality.chi2_per_dof, 2.0);
  EXPECT_GT(r->fit_quality.p_value, 1e-3);
}

// The fitted values do not depend on whether the file says 3e4 or 3 N m/rad.
TEST(SoftServoFit, ResultDoesNotDependOnTheFilesJointStiffness) {
  const model::RobotModel truth = SoftServo();
  Experiment ex = RandomCases(truth, 30, 21);
  Measure(truth, 0.01, 0.02, 22, &ex);
  model::RobotModel soft_start = Ef1();
  for (auto& leg : soft_start.legs)
    for (auto& j : leg.joints) j.stiffness_Nm_per_rad = 3.0;
  IdentifyResult a = util::ValueOrThrow(Identify(Ef1(), ex));
  IdentifyResult b = util::ValueOrThrow(Identify(soft_start, ex));
  for (std::size_t i = 0; i < a.parameters.size(); ++i)
    EXPECT_NEAR(a.parameters[i].value / b.parameters[i].value, 1.0, 1e-5) << a.parameters[i].name;
}

// Position only: the knee's column is parallel to link 2's z bending (so no
// set of foot positions separates them); the rotation rows do.
TEST(SoftServoFit, RotationRowsSeparateKneeFromLinkBending) {
  const model::RobotModel truth = SoftServo();
  Experiment pos = RandomCases(truth, 30, 31), full = pos;
  Measure(truth, 0.02, 0.0, 32, &pos);
  Measure(truth, 0.02, 0.05, 32, &full);
  IdentifyOptions fit_all;
  fit_all.joints = JointTreatment::kFit;
  fit_all.joint_prior_rel_sigma = 0.0;
  // Sensitivities at the truth.
  IdentifyResult rp = util::ValueOrThrow(Identify(truth, pos, fit_all, &truth));
  IdentifyResult rf = util::ValueOrThrow(Identify(truth, full, fit_all, &truth));
  auto mp = ByName(rp), mf = ByName(rf);
  EXPECT_GT(mp["q3.stiffness"]->data_rel_std, 0.2);
  EXPECT_GT(mp["link2.EI_z"]->data_rel_std, 0.2);
  for (const ParameterEstimate& p : rf.parameters) EXPECT_LT(p.data_rel_std, 0.03) << p.name;
}

// Joints held at EF-I's 3e4 N m/rad on soft-servo data: the verdict says the
// fit is poor and the refit with the joints free explains the data.
TEST(SoftServoFit, HeldJointsGiveAPoorFitAndTheDiagnosisNamesThem) {
  const model::RobotModel truth = SoftServo();
  Experiment ex = RandomCases(truth, 30, 41);
  Measure(truth, 0.01, 0.02, 42, &ex);
  IdentifyOptions o;
  o.joints = JointTreatment::kFix;
  IdentifyResult r = util::ValueOrThrow(Identify(Ef1(), ex, o, &truth));
  EXPECT_FALSE(r.fit_quality.ok);
  EXPECT_GT(r.fit_quality.chi2_per_dof, 4.0);
  EXPECT_LT(r.fit_quality.p_value, 1e-6);
  EXPECT_LT(r.fit_quality.chi2_per_dof_joints_free, 2.0);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("FIT QUALITY"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.fit_quality.diagnosis.find("q3.stiffness"), std::string::npos)
      << r.fit_quality.diagnosis;
  EXPECT_NE(r.fit_quality.diagnosis.find("--joints fit"), std::string::npos);
  ASSERT_FALSE(r.fit_quality.worst.empty());
}

// EF-I's rigid joints: auto holds them (nothing to identify), never fails.
TEST(SoftServoFit, AutoHoldsRigidJoints) {
  const model::RobotModel truth = Ef1();
  Experiment ex = RandomCases(truth, 30, 51);
  Measure(truth, 0.01, 0.02, 52, &ex);
  IdentifyResult r =
      util::ValueOrThrow(Identify(testing::WithLinkK(truth, 500), ex, IdentifyOptions{}, &truth));
  for (const ParameterEstimate& p : r.parameters) {
    if (p.unit == "N m/rad") {
      EXPECT_TRUE(p.fixed) << p.name;
      EXPECT_DOUBLE_EQ(p.value, 3e4);
    } else {
      EXPECT_TRUE(p.identifiable) << p.name;
      EXPECT_LT(std::abs(p.value / *p.truth - 1.0), 0.03) << p.name;
    }
  }
  EXPECT_TRUE(r.fit_quality.ok);
}

// The static tag-bias scale is estimated from the residuals: cases whose true
// noise is N + 2.5 S (displacement) and N_r + 0.4 S_r (rotation), stated as
// N + S: the fit recovers 2.5 and 0.4, and chi2/dof comes out near 1.
TEST(StaticBias, VarianceComponentsRecoverTheScale) {
  const model::RobotModel truth = SoftServo();
  Experiment ex = RandomCases(truth, 60, 61);
  std::mt19937 rng(62);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Matrix3d Nd = Eigen::Vector3d(1.0, 0.8, 2.0).cwiseAbs2().asDiagonal() * 1e-10;
  const Eigen::Matrix3d Sd = Eigen::Vector3d(1.5, 1.0, 3.0).cwiseAbs2().asDiagonal() * 1e-10;
  const double rad = util::kRadPerDeg;
  const Eigen::Matrix3d Nr = Eigen::Vector3d(0.01, 0.02, 0.01).cwiseAbs2().asDiagonal() * rad * rad;
  const Eigen::Matrix3d Sr = Eigen::Vector3d(0.03, 0.02, 0.03).cwiseAbs2().asDiagonal() * rad * rad;
  const Eigen::Matrix3d Ld = Eigen::LLT<Eigen::Matrix3d>(Nd + 2.5 * Sd).matrixL();
  const Eigen::Matrix3d Lr = Eigen::LLT<Eigen::Matrix3d>(Nr + 0.4 * Sr).matrixL();
  for (BenchCase& c : ex.cases) {
    BenchPrediction p = util::ValueOrThrow(PredictBenchCase(truth, c));
    c.measured_displacement_m = p.displacement_m + Ld * Eigen::Vector3d(n(rng), n(rng), n(rng));
    c.measured_rotation_rad = p.rotation_rad + Lr * Eigen::Vector3d(n(rng), n(rng), n(rng));
    c.has_measurement = c.has_rotation = true;
    c.measurement_cov_m2 = Nd + Sd;
    c.measurement_static_cov_m2 = Sd;
    c.rotation_cov_rad2 = Nr + Sr;
    c.rotation_static_cov_rad2 = Sr;
  }
  IdentifyResult r = util::ValueOrThrow(Identify(Ef1(), ex, IdentifyOptions{}, &truth));
  EXPECT_TRUE(r.summary.static_bias_estimated);
  EXPECT_NEAR(r.summary.static_bias_scale_displacement, 2.5, 0.6);
  EXPECT_NEAR(r.summary.static_bias_scale_rotation, 0.4, 0.2);
  EXPECT_NEAR(r.fit_quality.chi2_per_dof, 1.0, 0.1);
  IdentifyOptions off;
  off.estimate_static_bias = false;
  IdentifyResult r0 = util::ValueOrThrow(Identify(Ef1(), ex, off, &truth));
  EXPECT_FALSE(r0.summary.static_bias_estimated);
  EXPECT_DOUBLE_EQ(r0.summary.static_bias_scale_displacement, 1.0);
}

// chi-square survival function against tabulated values (Abramowitz & Stegun
// table 26.8 / any chi2 table): P(chi2_1 >= 3.841) = 0.05, P(chi2_10 >= 18.307)
// = 0.05, P(chi2_2 >= x) = exp(-x/2) exactly.
TEST(FitQuality, ChiSquareSurvivalFunction) {
  EXPECT_NEAR(RegularizedGammaQ(0.5, 3.841 / 2), 0.05, 2e-4);
  EXPECT_NEAR(RegularizedGammaQ(5.0, 18.307 / 2), 0.05, 2e-4);
  EXPECT_NEAR(RegularizedGammaQ(50.0, 124.342 / 2), 0.05, 2e-4);  // chi2_100, 0.95 quantile
  EXPECT_NEAR(RegularizedGammaQ(50.0, 135.807 / 2), 0.01, 2e-4);  // chi2_100, 0.99 quantile
  for (double x : {0.1, 1.0, 7.0, 40.0})
    EXPECT_NEAR(RegularizedGammaQ(1.0, x / 2), std::exp(-x / 2), 1e-12);
}

}  // namespace
}  // namespace fgc::calib
