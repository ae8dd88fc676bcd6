// Experiment planning: the greedy design makes all link parameters
// identifiable, beats an arbitrary design of the same size, and reports the
// joints as unidentifiable.
#include <gtest/gtest.h>

#include <set>

#include "calib/plan.h"
#include "calib_test_helpers.h"

namespace fgc::calib {
namespace {

double MinSingular(const model::RobotModel& robot, const std::vector<BenchCase>& cases,
                   double sigma_m) {
  Eigen::MatrixXd S(3 * cases.size(), 6);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Eigen::MatrixXd Si;
    Eigen::Vector3d d;
    EXPECT_TRUE(CaseSensitivity(robot, cases[i], sigma_m, &Si, &d).ok());
    S.middleRows(3 * i, 3) = Si.leftCols(6);
  }
  return Eigen::JacobiSVD<Eigen::MatrixXd>(S).singularValues().minCoeff();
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
  const double planned = MinSingular(robot, plan.experiment.cases, 0.05e-3);
  const double arbitrary = MinSingular(robot, other.cases, 0.05e-3);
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
  o = PlanOptions{};
  o.accept = [](const BenchCase&) { return false; };
  util::Expected<ExperimentPlan> p = PlanExperiment(robot, o);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("no feasible candidate"), std::string::npos);
}

}  // namespace
}  // namespace fgc::calib
