// Experiment planning: the greedy design makes all link parameters
// identifiable, beats an arbitrary design of the same size, and reports EF-I's
// joints as unidentifiable; over every parameter: soft servos are planned
// for (all nine within 3 % with rotation rows, knee/link2 degenerate without),
// and the predicted std agrees with finite differences of the forward statics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "calib_test_helpers.h"
#include "fgc/calib/plan.h"
#include "fgc/util/units.h"

namespace fgc::calib {
namespace {

// Smallest singular value over the six link columns; rotation rows at sigma_rad
// when > 0 (as the default plan uses them).
double MinSingular(const model::RobotModel& robot, const std::vector<BenchCase>& cases,
                   double sigma_m, double sigma_rad = 0.0) {
  const int m = sigma_rad > 0 ? 6 : 3;
  Eigen::MatrixXd S(m * cases.size(), 6);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Eigen::MatrixXd Si;
    Eigen::Vector3d d;
    EXPECT_TRUE(CaseSensitivity(robot, cases[i], sigma_m, m == 6, sigma_rad, &Si, &d).ok());
    EXPECT_EQ(Si.rows(), m);
    S.middleRows(m * i, m) = Si.leftCols(6);
  }
  return Eigen::JacobiSVD<Eigen::MatrixXd>(S).singularValues().minCoeff();
}

model::RobotModel SoftServo() {
  return util::ValueOrThrow(
      model::LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/soft_servo_example.yaml"));
}

// The options of the soft-servo design tests: 24 cases, 50 g, 0.02 mm, 0.05 deg.
PlanOptions SoftOptions() {
  PlanOptions o;
  o.num_cases = 24;
  o.mass_kg = 0.05;
  o.sigma_mm = 0.02;
  o.sigma_deg = 0.05;
  return o;
}

double RelStdOf(const PlanSummary& s, const std::string& name) {
  for (std::size_t i = 0; i < s.fitted_names.size(); ++i)
    if (s.fitted_names[i] == name) return s.fitted_rel_std[i];
  ADD_FAILURE() << name << " not fitted";
  return std::nan("");
}

// Scales parameter `name` (linkN.EI_x / linkN.EI_z / qN.stiffness) of leg `li` by exp(h).
void ScaleParameter(model::RobotModel* robot, int li, const std::string& name, double h) {
  model::LegModel& leg = robot->legs[li];
  for (model::Link& l : leg.links) {
    if (name == l.name + ".EI_x") return void(l.k_x_N_per_m *= std::exp(h));  // EI = k L^3 / 3
    if (name == l.name + ".EI_z") return void(l.k_z_N_per_m *= std::exp(h));
  }
  for (model::Joint& j : leg.joints)
    if (name == j.name + ".stiffness") return void(j.stiffness_Nm_per_rad *= std::exp(h));
  FAIL() << "unknown parameter " << name;
}

// Relative std of every named parameter from the Fisher information of the
// cases, built from central differences of PredictBenchCase (no autodiff, no
// CaseSensitivity): rows displacement / sigma_m and, with rotation, the
// rotation vector / sigma_rad.
Eigen::VectorXd FiniteDifferenceRelStd(const model::RobotModel& robot,
                                       const std::vector<BenchCase>& cases,
                                       const std::vector<std::string>& names, double sigma_m,
                                       double sigma_rad, bool rotation) {
  const double h = 1e-4;
  model::LegStaticsOptions tight;
  tight.tolerance_m = 1e-14;
  tight.tolerance_N = 1e-12;
  const int m = rotation ? 6 : 3, n = static_cast<int>(names.size());
  Eigen::MatrixXd J(m * cases.size(), n);
  for (int k = 0; k < n; ++k) {
    model::RobotModel plus = robot, minus = robot;
    ScaleParameter(&plus, cases[0].leg_index, names[k], h);
    ScaleParameter(&minus, cases[0].leg_index, names[k], -h);
    for (std::size_t c = 0; c < cases.size(); ++c) {
      const BenchPrediction a = util::ValueOrThrow(PredictBenchCase(plus, cases[c], tight));
      const BenchPrediction b = util::ValueOrThrow(PredictBenchCase(minus, cases[c], tight));
      J.block(m * c, k, 3, 1) = (a.displacement_m - b.displacement_m) / (2 * h * sigma_m);
      if (rotation)
        J.block(m * c + 3, k, 3, 1) = (a.rotation_rad - b.rotation_rad) / (2 * h * sigma_rad);
    }
  }
  const Eigen::MatrixXd FI = J.transpose() * J;
  return FI.inverse().diagonal().cwiseSqrt();
}

TEST(Plan, MakesLinksIdentifiableAndBeatsAnArbitraryDesign) {
  model::RobotModel robot = testing::WithLinkK(testing::Ef1(), 500);
  PlanOptions o;
  o.num_cases = 10;
  o.grid_points = 3;
  ExperimentPlan plan = util::ValueOrThrow(PlanExperiment(robot, o));
  ASSERT_EQ(plan.cases.size(), 10u);
  EXPECT_EQ(plan.summary.candidates + plan.summary.rejected, 27 * 6);
  // Worst predicted relative std below 5 % with sigma = 0.05 mm.
  EXPECT_LT(plan.summary.predicted_rel_std.maxCoeff(), 0.05);
  for (double s : plan.summary.joint_rel_std) EXPECT_GT(s, 1.0);
  std::set<std::string> distinct;
  for (const PlannedCase& c : plan.cases) {
    distinct.insert(std::to_string(c.config.q_cmd_rad[0]) + std::to_string(c.config.q_cmd_rad[1]) +
                    std::to_string(c.config.q_cmd_rad[2]) + std::to_string(c.config.force_N.x()) +
                    std::to_string(c.config.force_N.y()) + std::to_string(c.config.force_N.z()));
    EXPECT_NEAR(c.config.force_N.norm(), 0.1 * 9.81, 1e-12);
    EXPECT_LE(c.predicted_displacement_m.norm(), 0.020);
  }
  EXPECT_EQ(distinct.size(), plan.cases.size());
  // The criterion never decreases along the greedy sequence.
  for (std::size_t k = 1; k < plan.cases.size(); ++k)
    EXPECT_GE(plan.cases[k].min_singular_value_after,
              plan.cases[k - 1].min_singular_value_after - 1e-9);
  // Against the first 10 cases of a deterministic spread with the same load size.
  Experiment other = testing::MakeCases(robot, 10);
  for (BenchCase& c : other.cases) c.force_N *= 0.1 * 9.81;
  // Default plan: displacement + rotation rows (0.05 deg), EF-I's joints held.
  const double sigma_rad = 0.05 * util::kRadPerDeg;
  const double planned = MinSingular(robot, plan.experiment.cases, 0.05e-3, sigma_rad);
  const double arbitrary = MinSingular(robot, other.cases, 0.05e-3, sigma_rad);
  EXPECT_GT(planned, arbitrary);
  EXPECT_NEAR(planned, plan.summary.singular_values.minCoeff(), 1e-6 * planned);
}

TEST(Plan, ValidatesOptions) {
  model::RobotModel robot = testing::Ef1();
  PlanOptions o;
  o.leg = "XX";
  EXPECT_FALSE(PlanExperiment(robot, o).ok());
  o = PlanOptions{};
  o.num_cases = 0;
  EXPECT_FALSE(PlanExperiment(robot, o).ok());
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    o = PlanOptions{};
    o.sigma_deg = bad;
    util::Expected<ExperimentPlan> p = PlanExperiment(robot, o);
    ASSERT_FALSE(p.ok()) << bad;
    EXPECT_EQ(p.status().message().rfind("sigma_deg:", 0), 0u) << p.status().message();
  }
  o = PlanOptions{};
  o.accept = [](const BenchCase&) { return false; };
  util::Expected<ExperimentPlan> p = PlanExperiment(robot, o);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("no feasible candidate"), std::string::npos);
}

// Soft servos (2.4-4.6 N m/rad): auto plans for all nine parameters and, with
// the foot rotation measured, the 24 cases determine each within 3 %.
TEST(Plan, SoftServoAllNineWithRotation) {
  const model::RobotModel robot = SoftServo();
  const ExperimentPlan plan = util::ValueOrThrow(PlanExperiment(robot, SoftOptions()));
  const PlanSummary& s = plan.summary;
  ASSERT_EQ(plan.cases.size(), 24u);
  EXPECT_TRUE(s.rotation);
  const std::vector<std::string> all = {"link1.EI_x",   "link1.EI_z",   "link2.EI_x",
                                        "link2.EI_z",   "link3.EI_x",   "link3.EI_z",
                                        "q1.stiffness", "q2.stiffness", "q3.stiffness"};
  EXPECT_EQ(s.fitted_names, all);
  ASSERT_EQ(s.fitted_rel_std.size(), 9);
  EXPECT_EQ(s.joint_fitted, std::vector<bool>(3, true));
  for (int i = 0; i < 9; ++i) EXPECT_LE(s.fitted_rel_std[i], 0.03) << all[i];
  // The auto criterion (average design of 24 candidates) found each joint identifiable.
  for (double r : s.joint_rel_std_all_candidates) EXPECT_LE(r, 0.05);
  // Old fields: the links' part, and the joints "if fitted" = fitted here.
  ASSERT_EQ(s.predicted_rel_std.size(), 6);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(s.predicted_rel_std[i], s.fitted_rel_std[i]);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(s.joint_rel_std[j], s.fitted_rel_std[6 + j], 1e-9);
  EXPECT_EQ(s.singular_values.size(), 9);
  EXPECT_DOUBLE_EQ(plan.experiment.default_sigma_deg, 0.05);
  EXPECT_DOUBLE_EQ(plan.experiment.default_sigma_mm, 0.02);
  // fix: links only, even for soft servos.
  PlanOptions o = SoftOptions();
  o.joints = JointTreatment::kFix;
  const ExperimentPlan fixed = util::ValueOrThrow(PlanExperiment(robot, o));
  EXPECT_EQ(fixed.summary.fitted_names, std::vector<std::string>(all.begin(), all.begin() + 6));
}

// Without the rotation rows the knee servo and link 2's z bending move the foot
// (nearly) along the same directions: fitting both leaves both poorly
// determined, and auto holds the knee.
TEST(Plan, SoftServoWithoutRotationKneeAndLink2Degenerate) {
  const model::RobotModel robot = SoftServo();
  PlanOptions o = SoftOptions();
  o.rotation = false;
  o.joints = JointTreatment::kFit;
  const ExperimentPlan fit = util::ValueOrThrow(PlanExperiment(robot, o));
  EXPECT_FALSE(fit.summary.rotation);
  ASSERT_EQ(fit.summary.fitted_names.size(), 9u);
  EXPECT_GT(RelStdOf(fit.summary, "q3.stiffness"), 0.10);
  EXPECT_GT(RelStdOf(fit.summary, "link2.EI_z"), 0.10);
  EXPECT_LT(RelStdOf(fit.summary, "link1.EI_x"), 0.03);  // the others still fine
  // The two displacement columns over the planned cases: nearly parallel.
  const int li = robot.LegIndex("LF");
  const std::vector<std::string> pair = {"link2.EI_z", "q3.stiffness"};
  Eigen::MatrixXd cols(3 * fit.cases.size(), 2);
  for (std::size_t c = 0; c < fit.cases.size(); ++c) {
    for (int k = 0; k < 2; ++k) {
      model::RobotModel plus = robot, minus = robot;
      ScaleParameter(&plus, li, pair[k], 1e-4);
      ScaleParameter(&minus, li, pair[k], -1e-4);
      cols.block(3 * c, k, 3, 1) =
          util::ValueOrThrow(PredictBenchCase(plus, fit.cases[c].config)).displacement_m -
          util::ValueOrThrow(PredictBenchCase(minus, fit.cases[c].config)).displacement_m;
    }
  }
  const double cosine =
      std::abs(cols.col(0).dot(cols.col(1))) / (cols.col(0).norm() * cols.col(1).norm());
  EXPECT_GT(cosine, 0.99);
  // auto: the knee is not identifiable from an average design, so it is held.
  o.joints = JointTreatment::kAuto;
  const ExperimentPlan autop = util::ValueOrThrow(PlanExperiment(robot, o));
  ASSERT_EQ(autop.summary.joint_fitted.size(), 3u);
  EXPECT_FALSE(autop.summary.joint_fitted[2]);
  EXPECT_GT(autop.summary.joint_rel_std_all_candidates[2], 0.05);
  EXPECT_EQ(std::count(autop.summary.fitted_names.begin(), autop.summary.fitted_names.end(),
                       "q3.stiffness"),
            0);
  EXPECT_DOUBLE_EQ(autop.experiment.default_sigma_deg, Experiment{}.default_sigma_deg);
}

// EF-I's 3e4 N m/rad servos: auto plans for the links only (as before joints
// were considered); fit would ask for the impossible.
TEST(Plan, RigidJointsAutoPlansLinksOnly) {
  const model::RobotModel robot = testing::Ef1();
  PlanOptions o;
  o.grid_points = 3;
  o.num_cases = 12;
  const ExperimentPlan plan = util::ValueOrThrow(PlanExperiment(robot, o));
  const PlanSummary& s = plan.summary;
  EXPECT_EQ(s.fitted_names, s.parameter_names);
  EXPECT_EQ(s.fitted_names.size(), 6u);
  EXPECT_EQ(s.joint_fitted, std::vector<bool>(3, false));
  for (double r : s.joint_rel_std_all_candidates) EXPECT_GT(r, 1.0);
  for (double r : s.joint_rel_std) EXPECT_GT(r, 1.0);
  EXPECT_LT(s.fitted_rel_std.maxCoeff(), 0.05);
  o.joints = JointTreatment::kFit;
  const ExperimentPlan fit = util::ValueOrThrow(PlanExperiment(robot, o));
  ASSERT_EQ(fit.summary.fitted_names.size(), 9u);
  EXPECT_GT(fit.summary.fitted_rel_std.tail(3).minCoeff(), 1.0);
}

// The plan's predicted relative std is what the Fisher information of its
// cases says, computed independently from central differences of the forward
// statics; the predicted displacement and rotation are PredictBenchCase's.
TEST(Plan, PredictedStdMatchesFiniteDifferenceFisher) {
  const model::RobotModel robot = SoftServo();
  for (bool rotation : {true, false}) {
    PlanOptions o = SoftOptions();
    o.rotation = rotation;
    const ExperimentPlan plan = util::ValueOrThrow(PlanExperiment(robot, o));
    std::vector<BenchCase> cases;
    for (const PlannedCase& pc : plan.cases) cases.push_back(pc.config);
    const Eigen::VectorXd fd =
        FiniteDifferenceRelStd(robot, cases, plan.summary.fitted_names, o.sigma_mm * 1e-3,
                               o.sigma_deg * util::kRadPerDeg, rotation);
    ASSERT_EQ(fd.size(), plan.summary.fitted_rel_std.size());
    // Both are first order at the same point: they agree far inside 1 % (FD
    // error ~h^2 and the statics tolerance); 1 % still catches a wrong
    // sigma, row or column (those move it by tens of %).
    for (int i = 0; i < fd.size(); ++i)
      EXPECT_NEAR(plan.summary.fitted_rel_std[i] / fd[i], 1.0, 0.01)
          << plan.summary.fitted_names[i] << (rotation ? " (rotation)" : " (displacement)");
    for (const PlannedCase& pc : plan.cases) {
      const BenchPrediction p = util::ValueOrThrow(PredictBenchCase(robot, pc.config));
      EXPECT_LT((pc.predicted_displacement_m - p.displacement_m).norm(), 1e-9);
      if (rotation) {
        EXPECT_LT((pc.predicted_rotation_rad - p.rotation_rad).norm(), 1e-9);
        EXPECT_GT(p.rotation_rad.norm(), 1e-3);  // soft servos: mrad-level rotations
      }
    }
  }
}

}  // namespace
}  // namespace fgc::calib
