// Whole-robot sag experiments (type: sag): parsing and errors, the residual's
// finite-difference Jacobian against an independent difference of the
// prediction, and identification from a simulated sag test of the true EF-I
// (data/robots/ef1.yaml) with a perturbed start.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "calib_test_helpers.h"
#include "fgc/calib/identify.h"
#include "fgc/calib/sag_prediction.h"
#include "fgc/util/units.h"

namespace fgc::calib {
namespace {

using testing::Ef1;

// Sag cases: ceiling, wall and a 135 deg incline, all four or three stance
// legs, several leg postures (so the links bend in different proportions).
const char* kSagYaml = R"YAML(format_version: 1
name: "EF-I sag (test)"
type: sag
default_sigma_mm: 0.01
default_sigma_deg: 0.005
cases:
  - {name: ceil_nominal, climbing_angle_deg: 180, stance_legs: [LF, RF, LH, RH], q_cmd_rad: nominal, payload_kg: 0.2}
  - name: ceil_crouch
    climbing_angle_deg: 180
    stance_legs: [LF, RF, LH, RH]
    q_cmd_rad: {LF: [0.2, 0.3, -0.4], RF: [-0.2, 0.3, -0.4], LH: [0.2, 0.3, -0.4], RH: [-0.2, 0.3, -0.4]}
    payload_kg: 0.3
    reference_payload_kg: 0.1
  - {name: wall_nominal, climbing_angle_deg: 90, stance_legs: [LF, RF, LH, RH], payload_kg: 0.2}
  - name: wall_spread
    climbing_angle_deg: 90
    stance_legs: [LF, RF, LH, RH]
    q_cmd_deg: {LF: [25, -15, 20], RF: [-25, -15, 20], LH: [-25, -15, 20], RH: [25, -15, 20]}
    payload_kg: 0.25
  - {name: ceil_tripod, climbing_angle_deg: 180, stance_legs: [LF, RF, LH], payload_kg: 0.15}
  - name: incline_knee
    climbing_angle_deg: 135
    stance_legs: [LF, RF, LH, RH]
    q_cmd_rad: {LF: [0.1, 0.2, -0.3], RF: [-0.1, 0.2, -0.3], LH: [0.1, 0.2, -0.3], RH: [-0.1, 0.2, -0.3]}
    payload_kg: 0.2
)YAML";

Experiment LoadSag(const model::RobotModel& robot, const std::string& text = kSagYaml) {
  Experiment ex = util::ValueOrThrow(ParseExperimentYaml(text, "sag_test.yaml"));
  util::ThrowIfError(ResolveExperiment(robot, &ex));
  return ex;
}

void SimulateSag(const model::RobotModel& truth, Experiment* ex) {
  for (SagCase& c : ex->sag_cases) {
    auto p = PredictSagCase(truth, c);
    if (!p.ok()) throw std::runtime_error("case " + c.name + ": " + p.status().message());
    c.measured_pose_change = p.value().pose_change;
    c.has_measurement = true;
  }
}

model::RobotModel Perturbed(model::RobotModel r) {
  const double f[3][2] = {{1.25, 0.8}, {0.85, 1.2}, {1.3, 0.75}};
  for (auto& leg : r.legs)
    for (int l = 0; l < leg.num_links(); ++l) {
      leg.links[l].k_x_N_per_m *= f[l][0];
      leg.links[l].k_z_N_per_m *= f[l][1];
    }
  return r;
}

TEST(SagExperiment, ParsesCasesAndMixesWithBench) {
  const model::RobotModel robot = Ef1();
  std::string mixed = std::string(kSagYaml) +
                      "  - {name: b1, type: bench, leg: LF, q_cmd_rad: [0.1, 0.2, -0.3], load: "
                      "{force_N: [0, 0, -1]}, measured: {displacement_mm: [0, 0, -1]}}\n";
  Experiment ex = LoadSag(robot, mixed);
  ASSERT_EQ(ex.sag_cases.size(), 6u);
  ASSERT_EQ(ex.cases.size(), 1u);
  const SagCase& c = ex.sag_cases[3];
  EXPECT_NEAR(c.climbing_angle_rad, util::kPi / 2, 1e-12);
  ASSERT_EQ(c.q_cmd_rad.size(), 4u);
  EXPECT_NEAR(c.q_cmd_rad[1][0], -25.0 * util::kRadPerDeg, 1e-12);  // RF, from degrees
  EXPECT_NEAR(ex.sag_cases[1].reference_payload_kg, 0.1, 1e-15);
  EXPECT_EQ(ex.sag_cases[4].stance_indices.size(), 3u);
  EXPECT_EQ(ex.sag_cases[0].q_cmd_rad[2], robot.legs[2].q_nominal_rad);
  // Round trip through ExperimentToYaml keeps the sag cases.
  Experiment back = util::ValueOrThrow(ParseExperimentYaml(ExperimentToYaml(ex), "rt.yaml"));
  util::ThrowIfError(ResolveExperiment(robot, &back));
  ASSERT_EQ(back.sag_cases.size(), 6u);
  ASSERT_EQ(back.cases.size(), 1u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(back.sag_cases[k].climbing_angle_rad, ex.sag_cases[k].climbing_angle_rad, 1e-9);
    EXPECT_EQ(back.sag_cases[k].stance_indices, ex.sag_cases[k].stance_indices);
    for (int l = 0; l < 4; ++l)
      EXPECT_LT((back.sag_cases[k].q_cmd_rad[l] - ex.sag_cases[k].q_cmd_rad[l]).norm(), 1e-9);
    EXPECT_EQ(back.sag_cases[k].payload_kg, ex.sag_cases[k].payload_kg);
  }
}

TEST(SagExperiment, PoseChangeLinearInPayloadAndCompliance) {
  // Physical checks independent of the fit: for small loads the pose change
  // is linear in the payload, and scaling every stiffness by 2 halves it.
  const model::RobotModel robot = Ef1();
  Experiment ex = LoadSag(robot);
  SagCase c = ex.sag_cases[0];
  const Vector6d d1 = util::ValueOrThrow(PredictSagCase(robot, c)).pose_change;
  c.payload_kg = 0.1;
  const Vector6d d05 = util::ValueOrThrow(PredictSagCase(robot, c)).pose_change;
  EXPECT_GT(d1.head<3>().norm(), 1e-5);  // > 10 micrometres for 0.2 kg
  EXPECT_NEAR(d05.head<3>().norm() / d1.head<3>().norm(), 0.5, 0.05);
  // Stiffer links (all x2) halve the (small) sag change.
  model::RobotModel stiff = robot;
  for (auto& leg : stiff.legs)
    for (auto& l : leg.links) l.k_x_N_per_m *= 2, l.k_z_N_per_m *= 2;
  for (auto& leg : stiff.legs)
    for (auto& j : leg.joints) j.stiffness_Nm_per_rad *= 2;
  const Vector6d ds = util::ValueOrThrow(PredictSagCase(stiff, ex.sag_cases[0])).pose_change;
  EXPECT_NEAR(ds.head<3>().norm() / d1.head<3>().norm(), 0.5, 0.05);
}

TEST(SagExperiment, JacobianMatchesIndependentFiniteDifferences) {
  const model::RobotModel robot = Perturbed(Ef1());
  Experiment ex = LoadSag(robot);
  SimulateSag(Ef1(), &ex);
  const std::vector<StiffnessParameter> params =
      MakeStiffnessParameters(robot, ParameterScope::kShared);
  for (int k : {1, 3}) {
    const SagCase& c = ex.sag_cases[k];
    const std::vector<int> idx = SagCaseParameters(robot, params, c);
    const Eigen::Matrix<double, 6, 6> W = SagCaseWhitening(ex, c);
    std::unique_ptr<ceres::CostFunction> cost(MakeSagCaseCost(robot, params, idx, c, W));
    const int n = static_cast<int>(idx.size());
    std::vector<double> x(n);
    for (int e = 0; e < n; ++e) x[e] = std::log(ParameterValue(robot, params[idx[e]]));
    std::vector<const double*> pv(n);
    std::vector<std::vector<double>> jac(n, std::vector<double>(6));
    std::vector<double*> jp(n);
    for (int e = 0; e < n; ++e) pv[e] = &x[e], jp[e] = jac[e].data();
    Vector6d r;
    ASSERT_TRUE(cost->Evaluate(pv.data(), r.data(), jp.data()));
    // Independent: an absolute central step of 0.01 through PredictSagCase directly.
    for (int e = 0; e < n; ++e) {
      const double h = 1e-2;
      model::RobotModel rp = robot, rm = robot;
      SetParameterValue(params[idx[e]], std::exp(x[e] + h), &rp);
      SetParameterValue(params[idx[e]], std::exp(x[e] - h), &rm);
      const Vector6d fd = W *
                          (util::ValueOrThrow(PredictSagCase(rp, c)).pose_change -
                           util::ValueOrThrow(PredictSagCase(rm, c)).pose_change) /
                          (2 * h);
      const Eigen::Map<const Vector6d> j(jac[e].data());
      EXPECT_LT((j - fd).norm(), 1e-3 * fd.norm() + 1e-6)
          << "case " << c.name << " parameter " << params[idx[e]].name << "\n"
          << j.transpose() << "\n"
          << fd.transpose();
    }
  }
}

TEST(SagExperiment, RecoversIdentifiableStiffnessFromPerturbedStart) {
  const model::RobotModel truth = Ef1();
  const model::RobotModel start = Perturbed(truth);
  Experiment ex = LoadSag(start);
  SimulateSag(truth, &ex);
  IdentifyOptions opt;
  opt.loss = RobustLoss::kNone;
  IdentifyResult res = util::ValueOrThrow(Identify(start, ex, opt, &truth));
  EXPECT_TRUE(res.summary.converged) << res.summary.BriefReport();
  EXPECT_LT(res.summary.rms_residual_mm, 1e-3);  // noise-free: the fit reproduces the sag
  // All six link EI are identifiable (data relative std 0.4-3.6 %) and, the data
  // being noise-free, recovered to the solver's precision (measured ~1e-9
  // relative); the joints (3e4 N m/rad) stay held.
  int identifiable_links = 0;
  for (const ParameterEstimate& p : res.parameters) {
    std::cout << p.name << " fit " << p.value << " truth " << *p.truth << " err "
              << 100 * (p.value / *p.truth - 1) << " % rel std " << p.data_rel_std
              << (p.identifiable ? " identifiable" : " NOT identifiable") << "\n";
    if (p.name.rfind("link", 0) != 0) continue;
    EXPECT_TRUE(p.identifiable) << p.name << " rel std " << p.data_rel_std;
    EXPECT_LT(p.data_rel_std, 0.05) << p.name;
    identifiable_links += p.identifiable ? 1 : 0;
    EXPECT_NEAR(p.value / *p.truth, 1.0, 1e-6) << p.name;
  }
  for (const SensitivityDirection& d : res.directions)
    std::cout << "sv " << d.singular_value << " log-std " << d.rel_std << "\n";
  for (const std::string& w : res.warnings) std::cout << "warning: " << w << "\n";
  EXPECT_EQ(identifiable_links, 6);
  // Honesty: any parameter not flagged identifiable has a warning naming it.
  for (const ParameterEstimate& p : res.parameters) {
    if (p.identifiable) continue;
    bool named = false;
    for (const std::string& w : res.warnings) named |= w.find(p.name) != std::string::npos;
    EXPECT_TRUE(named) << p.name;
  }
}

TEST(SagExperiment, BenchAndSagCasesFitTogether) {
  const model::RobotModel truth = Ef1();
  const model::RobotModel start = Perturbed(truth);
  Experiment ex = LoadSag(start);
  ex.sag_cases.resize(2);  // two sag cases + 6 bench cases on LF
  Experiment bench = testing::MakeCases(start, 6);
  testing::Simulate(truth, 0.0, 1, &bench);
  ex.cases = bench.cases;
  SimulateSag(truth, &ex);
  IdentifyOptions opt;
  opt.loss = RobustLoss::kNone;
  IdentifyResult res = util::ValueOrThrow(Identify(start, ex, opt, &truth));
  EXPECT_TRUE(res.summary.converged) << res.summary.BriefReport();
  EXPECT_EQ(res.cases.size(), 6u);
  EXPECT_EQ(res.sag_cases.size(), 2u);
  EXPECT_EQ(res.summary.dof, 6 * 3 + 2 * 6 - 6);
  for (const ParameterEstimate& p : res.parameters)
    if (!p.fixed) {
      EXPECT_NEAR(p.value / *p.truth, 1.0, 0.01) << p.name;
    }
}

TEST(SagExperiment, SingleCaseLeavesLinkCombinationsUnidentifiable) {
  // One ceiling case: 6 pose numbers, all legs share the links -> at most
  // combinations of the six EI; Identify must say so, not claim them.
  const model::RobotModel truth = Ef1();
  const model::RobotModel start = Perturbed(truth);
  Experiment ex = LoadSag(start);
  ex.sag_cases.resize(1);
  SimulateSag(truth, &ex);
  IdentifyOptions opt;
  opt.loss = RobustLoss::kNone;
  IdentifyResult res = util::ValueOrThrow(Identify(start, ex, opt, &truth));
  int unidentifiable_links = 0;
  for (const ParameterEstimate& p : res.parameters)
    if (p.name.find("EI") != std::string::npos && !p.identifiable) ++unidentifiable_links;
  EXPECT_GE(unidentifiable_links, 1);
  bool warned = false;
  for (const std::string& w : res.warnings)
    warned |= w.find("cannot identify the direction") != std::string::npos &&
              w.find("EI") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(SagExperiment, BadInputNamesFileAndKey) {
  const model::RobotModel robot = Ef1();
  const std::string missing = R"(format_version: 1
type: sag
cases:
  - {name: s1, climbing_angle_deg: 180, stance_legs: [LF, RF, LH, RH]}
)";
  auto r = ParseExperimentYaml(missing, "bad_sag.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("bad_sag.yaml:4"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("cases[0].payload_kg"), std::string::npos)
      << r.status().message();

  const std::string no_angle = R"(format_version: 1
type: sag
cases:
  - {name: s1, stance_legs: [LF], payload_kg: 0.1}
)";
  r = ParseExperimentYaml(no_angle, "bad_sag.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("cases[0].climbing_angle_deg"), std::string::npos)
      << r.status().message();

  const std::string unknown = R"(format_version: 1
type: sag
cases:
  - {name: s1, climbing_angle_deg: 180, stance_legs: [LF, XX, LH], payload_kg: 0.1}
)";
  r = ParseExperimentYaml(unknown, "bad_sag.yaml");
  ASSERT_TRUE(r.ok()) << r.status().message();  // leg names are checked against the robot
  Experiment ex = r.value();
  util::Status s = ResolveExperiment(robot, &ex);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("bad_sag.yaml:4"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("stance_legs"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("'XX'"), std::string::npos) << s.message();

  const std::string bad_q = R"(format_version: 1
type: sag
cases:
  - {name: s1, climbing_angle_deg: 180, stance_legs: [LF, RF, LH], payload_kg: 0.1, q_cmd_rad: {LF: [0.1, 0.2]}}
)";
  ex = util::ValueOrThrow(ParseExperimentYaml(bad_q, "bad_sag.yaml"));
  s = ResolveExperiment(robot, &ex);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("q_cmd.LF"), std::string::npos) << s.message();

  // Found by fuzzing: a tag id beyond int used to overflow a cast (UBSan).
  const std::string huge_id = R"(format_version: 1
type: sag
cases:
  - {name: s1, climbing_angle_deg: 90, stance_legs: [LF], payload_kg: 0.1,
     video: {tracks: t.csv, unloaded_frames: [0, 1], loaded_frames: [2, 3],
             surface_tags: [5e9], body_tags: [1], tag_size_mm: 10}}
)";
  r = ParseExperimentYaml(huge_id, "bad_sag.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("bad_sag.yaml:6: cases[0].video.surface_tags[0]: expected "
                                      "integer tag ids in 0..2147483647"),
            std::string::npos)
      << r.status().message();

  // No measurement -> Identify refuses, naming the case.
  ex = LoadSag(robot);
  auto id = Identify(robot, ex);
  ASSERT_FALSE(id.ok());
  EXPECT_NE(id.status().message().find("measured"), std::string::npos) << id.status().message();
}

}  // namespace
}  // namespace fgc::calib
