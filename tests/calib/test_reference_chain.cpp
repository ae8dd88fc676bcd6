// Independent anchor of the calibration (issue 18): the bench experiments in
// tests/calib/reference/*_bench.yaml were made by paper_chain.py, a pure-Python
// implementation of the paper's compliant chain that shares no code with the
// C++ model (its own DH products, complex-step Jacobian, Newton on the total
// potential). The C++ forward statics must reproduce its measurements, and the
// fit must recover its truth, so a defect common to PredictBenchCase and the
// fit (which invert each other in the other calib tests) cannot pass here.
//
// Tolerances: the generator's equilibrium is exact to ~1e-15 m/rad and it writes
// shortest round-trip decimals (displacements exact to ~1e-12 mm). The C++
// Newton converges quadratically far below its 1e-11 m stop (measured
// agreement: 3e-14 mm / 5e-15 deg soft servo, 3e-13 mm / 2e-13 deg EF-I), so
// the forward check allows 1e-9 mm and 1e-9 deg. The fit of the noise-free
// data recovers every fitted parameter to a relative 1e-8 (measured: 1.6e-13
// soft servo, 1.0e-11 EF-I).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

#include "calib_test_helpers.h"
#include "fgc/calib/bench_prediction.h"
#include "fgc/calib/experiment.h"
#include "fgc/calib/identify.h"
#include "fgc/util/units.h"

namespace fgc::calib {
namespace {

std::string Ref(const std::string& f) {
  return std::string(FGC_SOURCE_DIR) + "/tests/calib/reference/" + f;
}

model::RobotModel Robot(const std::string& f) {
  return util::ValueOrThrow(model::LoadRobot(std::string(FGC_TEST_DATA_DIR) + "/robots/" + f));
}

Experiment LoadResolved(const std::string& file, const model::RobotModel& robot) {
  Experiment ex = util::ValueOrThrow(LoadExperiment(Ref(file)));
  util::Status s = ResolveExperiment(robot, &ex);
  EXPECT_TRUE(s.ok()) << s.message();
  return ex;
}

double WorstRelativeError(const IdentifyResult& r) {
  double worst = 0.0;
  for (const ParameterEstimate& p : r.parameters)
    worst = std::max(worst, std::abs(p.value / *p.truth - 1.0));
  return worst;
}

// The C++ forward statics of the truth against the independent generator.
void ExpectForwardMatches(const std::string& file, const std::string& truth_file) {
  const model::RobotModel truth = Robot(truth_file);
  const Experiment ex = LoadResolved(file, truth);
  ASSERT_EQ(ex.cases.size(), 16u);
  EXPECT_EQ(ex.truth_robot_path.substr(ex.truth_robot_path.size() - truth_file.size()), truth_file);
  double worst_mm = 0.0, worst_deg = 0.0, smallest_mm = 1e9;
  for (const BenchCase& c : ex.cases) {
    ASSERT_TRUE(c.has_measurement && c.has_rotation) << c.name;
    const BenchPrediction p = util::ValueOrThrow(PredictBenchCase(truth, c));
    worst_mm = std::max(worst_mm, 1e3 * (p.displacement_m - c.measured_displacement_m).norm());
    worst_deg =
        std::max(worst_deg, util::kDegPerRad * (p.rotation_rad - c.measured_rotation_rad).norm());
    smallest_mm = std::min(smallest_mm, 1e3 * c.measured_displacement_m.norm());
  }
  std::cout << file << ": forward statics vs generator: worst " << worst_mm << " mm, " << worst_deg
            << " deg; smallest displacement " << smallest_mm << " mm\n";
  EXPECT_LT(worst_mm, 1e-9) << file;
  EXPECT_LT(worst_deg, 1e-9) << file;
  EXPECT_GT(smallest_mm, 0.05) << file;  // every case moves the foot measurably
}

TEST(ReferenceChain, ForwardStaticsMatchTheIndependentGeneratorSoftServo) {
  ExpectForwardMatches("soft_servo_bench.yaml", "soft_servo_example.yaml");
}

TEST(ReferenceChain, ForwardStaticsMatchTheIndependentGeneratorEf1) {
  ExpectForwardMatches("ef1_bench.yaml", "ef1.yaml");
}

// Soft servos: the fit starts from EF-I's file (3e4 N m/rad joints, EF-I's
// links) with default options (joints auto): all nine fitted and recovered.
TEST(ReferenceChain, RecoversSoftServoTruthFromEf1File) {
  const model::RobotModel start = Robot("ef1.yaml"), truth = Robot("soft_servo_example.yaml");
  const Experiment ex = LoadResolved("soft_servo_bench.yaml", start);
  const IdentifyResult r = util::ValueOrThrow(Identify(start, ex, IdentifyOptions{}, &truth));
  ASSERT_EQ(r.parameters.size(), 9u);
  std::cout << "soft servo: " << WorstRelativeError(r) << " worst relative error\n";
  for (const ParameterEstimate& p : r.parameters) {
    EXPECT_FALSE(p.fixed) << p.name;
    EXPECT_TRUE(p.identifiable) << p.name << " rel std " << p.data_rel_std;
    ASSERT_TRUE(p.truth.has_value());
    EXPECT_LT(std::abs(p.value / *p.truth - 1.0), 1e-8)
        << p.name << " " << p.value << " vs " << *p.truth;
    EXPECT_GT(std::abs(p.initial / *p.truth - 1.0), 0.3) << p.name;  // the start is far
  }
  EXPECT_LT(r.fit_quality.chi2, 1e-6);
}

// EF-I: start from EF-I's file with every link's tip stiffness at 500 N/m;
// joints auto (held: 3e4 N m/rad cannot be seen at 0.01 mm) and joints fix
// give the six link EI of the truth; the joints stay at the file's (= true) value.
TEST(ReferenceChain, RecoversEf1LinksWithJointsHeld) {
  const model::RobotModel truth = Robot("ef1.yaml");
  const model::RobotModel start = testing::WithLinkK(truth, 500.0);
  const Experiment ex = LoadResolved("ef1_bench.yaml", start);
  for (JointTreatment jt : {JointTreatment::kAuto, JointTreatment::kFix}) {
    IdentifyOptions o;
    o.joints = jt;
    const IdentifyResult r = util::ValueOrThrow(Identify(start, ex, o, &truth));
    ASSERT_EQ(r.parameters.size(), 9u);
    std::cout << "EF-I, joints " << ToString(jt) << ": " << WorstRelativeError(r)
              << " worst relative error\n";
    int links = 0;
    for (const ParameterEstimate& p : r.parameters) {
      ASSERT_TRUE(p.truth.has_value());
      EXPECT_LT(std::abs(p.value / *p.truth - 1.0), 1e-8)
          << ToString(jt) << " " << p.name << " " << p.value << " vs " << *p.truth;
      if (p.name.rfind("link", 0) == 0) {
        ++links;
        EXPECT_FALSE(p.fixed) << p.name;
        EXPECT_TRUE(p.identifiable) << p.name;
      } else {
        EXPECT_TRUE(p.fixed) << ToString(jt) << " " << p.name;
      }
    }
    EXPECT_EQ(links, 6);
    EXPECT_LT(r.fit_quality.chi2, 1e-6);
  }
}

}  // namespace
}  // namespace fgc::calib
