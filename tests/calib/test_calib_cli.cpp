// `fgc calibrate` and `fgc plan-experiment` end to end through the CLI:
// contract keys of report.json, usage errors (exit 2), runtime errors
// (exit 1, no output left behind).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "../cli_runner.h"
#include "calib_test_helpers.h"
#include "fgc/calib/experiment.h"
#include "fgc/util/units.h"

namespace fgc::calib {
namespace {

namespace fs = std::filesystem;

int RunFgc(const std::string& args, std::string* out = nullptr) {
  const cli_test::CliResult c = cli_test::Run(args);
  if (out) *out = c.all();
  return c.code;
}

class CalibCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fgc_calib_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    setenv("FGC_PYTHON", "/bin/true", 1);  // figures are not under test here
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string P(const std::string& f) const { return (dir_ / f).string(); }
  fs::path dir_;
};

TEST_F(CalibCli, CalibrateWritesFittedRobotAndContractReport) {
  model::RobotModel truth = testing::Ef1();
  Experiment ex = testing::MakeCases(truth, 12);
  testing::Simulate(truth, 0.02, 5, &ex);
  ASSERT_TRUE(SaveExperiment(ex, P("ex.yaml")).ok());
  // Start from a robot whose link stiffness is 0.6x / 1.6x the truth's (a fit
  // that does nothing, or writes the start back, fails below).
  model::RobotModel start = truth;
  for (auto& leg : start.legs)
    for (auto& l : leg.links) l.k_x_N_per_m *= 0.6, l.k_z_N_per_m *= 1.6;
  ASSERT_TRUE(model::SaveRobot(start, P("start.yaml")).ok());
  std::string out;
  const std::string robot = std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml";
  ASSERT_EQ(RunFgc("calibrate --robot " + P("start.yaml") + " --experiment " + P("ex.yaml") +
                       " --out " + P("fit.yaml") + " --report " + P("rep") + " --truth " + robot,
                   &out),
            0)
      << out;
  model::RobotModel fitted = util::ValueOrThrow(model::LoadRobot(P("fit.yaml")));
  // EF-I's tip stiffness (docs/ef1-facts.md §3, data/robots/ef1.yaml), every leg.
  const double kx[3] = {218.6, 302.7, 881.4}, kz[3] = {401.8, 516.2, 973.5};
  for (const auto& leg : fitted.legs)
    for (int l = 0; l < 3; ++l) {
      EXPECT_NEAR(leg.links[l].k_x_N_per_m / kx[l], 1.0, 0.05) << leg.name << " link " << l;
      EXPECT_NEAR(leg.links[l].k_z_N_per_m / kz[l], 1.0, 0.05) << leg.name << " link " << l;
    }
  nlohmann::json j = nlohmann::json::parse(std::ifstream(P("rep/report.json")));
  ASSERT_TRUE(j["parameters"].is_array());
  ASSERT_EQ(j["parameters"].size(), 9u);  // 3 links x 2 directions + 3 joints
  for (const auto& p : j["parameters"]) {
    for (const char* k :
         {"name", "value", "unit", "std", "ci95_low", "ci95_high", "identifiable", "truth"})
      EXPECT_TRUE(p.contains(k)) << k;
    const std::string name = p["name"].get<std::string>();
    if (name.rfind("link", 0) == 0) {  // fitted from the perturbed start
      EXPECT_TRUE(p["identifiable"].get<bool>()) << name;
      EXPECT_NEAR(p["value"].get<double>() / p["truth"].get<double>(), 1.0, 0.05) << name;
      EXPECT_NEAR(p["initial"].get<double>() / p["truth"].get<double>(),
                  name.find("EI_x") != std::string::npos ? 0.6 : 1.6, 1e-6)
          << name;
    }
    if (p["identifiable"].get<bool>()) {
      EXPECT_LE(p["ci95_low"].get<double>(), p["value"].get<double>());
      EXPECT_GE(p["ci95_high"].get<double>(), p["value"].get<double>());
    }
  }
  EXPECT_TRUE(j["correlation"]["matrix"].is_array());
  EXPECT_TRUE(j["jacobian_singular_values"].is_array());
  EXPECT_EQ(j["cases"].size(), 12u);
  EXPECT_TRUE(fs::exists(P("rep/cases.csv")));
}

// The soft-servo contract (issue 11), from outside: default options, the rigid
// EF-I file as start, a soft-servo bench experiment with rotation rows at
// 0.01 mm / 0.02 deg -> exit 0, all nine identifiable within 3 %; --joints fix
// on the same file -> fit_quality.ok false and a warning naming the joints. No
// third-party log line on stderr either way.
TEST_F(CalibCli, SoftServoContract) {
  const std::string data = FGC_TEST_DATA_DIR;
  model::RobotModel truth =
      util::ValueOrThrow(model::LoadRobot(data + "/robots/soft_servo_example.yaml"));
  Experiment ex = testing::MakeCases(truth, 30);
  for (std::size_t k = 0; k < ex.cases.size(); ++k) {  // 20-60 g hung masses, mixed directions
    BenchCase& c = ex.cases[k];
    c.mass_kg = 0.02 + 0.04 * ((k * 7) % 11) / 10.0;
    const Eigen::Vector3d dir(std::sin(2.1 * k), std::cos(1.7 * k + 0.4), std::sin(0.9 * k + 2.0));
    c.force_N = c.mass_kg * 9.81 * dir.normalized();
  }
  std::mt19937 rng(77);
  std::normal_distribution<double> n(0.0, 1.0);
  const double sd = 0.02 * util::kRadPerDeg;
  for (BenchCase& c : ex.cases) {
    BenchPrediction p = util::ValueOrThrow(PredictBenchCase(truth, c));
    c.measured_displacement_m = p.displacement_m + 1e-5 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    c.has_measurement = c.has_rotation = true;
    c.measured_rotation_rad = p.rotation_rad + sd * Eigen::Vector3d(n(rng), n(rng), n(rng));
    c.measurement_cov_m2 = Eigen::Matrix3d::Identity() * 1e-10;
    c.rotation_cov_rad2 = Eigen::Matrix3d::Identity() * sd * sd;
  }
  ASSERT_TRUE(SaveExperiment(ex, P("soft.yaml")).ok());
  const std::string base = "calibrate --robot " + data + "/robots/ef1.yaml --experiment " +
                           P("soft.yaml") + " --truth " + data + "/robots/soft_servo_example.yaml";
  const cli_test::CliResult ok =
      cli_test::Run(base + " --out " + P("fit.yaml") + " --report " + P("rep"));
  ASSERT_EQ(ok.code, 0) << ok.all();
  nlohmann::json j = nlohmann::json::parse(std::ifstream(P("rep/report.json")));
  ASSERT_EQ(j["parameters"].size(), 9u);
  for (const auto& p : j["parameters"]) {
    EXPECT_TRUE(p["identifiable"].get<bool>()) << p.dump();
    EXPECT_LT(std::abs(p["value"].get<double>() / p["truth"].get<double>() - 1.0), 0.03)
        << p.dump();
  }
  EXPECT_TRUE(j["fit_quality"]["ok"].get<bool>());
  for (const char* k : {"chi2", "dof", "chi2_per_dof", "p_value", "ok", "worst_cases"})
    EXPECT_TRUE(j["fit_quality"].contains(k)) << k;
  const cli_test::CliResult fix =
      cli_test::Run(base + " --joints fix --allow-unidentifiable --out " + P("fix.yaml") +
                    " --report " + P("rep_fix"));
  nlohmann::json jf = nlohmann::json::parse(std::ifstream(P("rep_fix/report.json")));
  EXPECT_FALSE(jf["fit_quality"]["ok"].get<bool>());
  EXPECT_NE(fix.out.find("WARNING: FIT QUALITY"), std::string::npos) << fix.all();
  EXPECT_NE(fix.out.find("q1.stiffness"), std::string::npos) << fix.all();
  EXPECT_NE(fix.out.find("--joints fit"), std::string::npos) << fix.all();
  for (const cli_test::CliResult* r : {&ok, &fix}) {
    for (const char* foreign : {"InitGoogleLogging", "ResidualBlock"})
      EXPECT_EQ(r->err.find(foreign), std::string::npos) << foreign << " in: " << r->err;
    EXPECT_EQ(cli_test::ForeignLogLine(r->err), "") << r->err;
  }
}

TEST_F(CalibCli, UsageAndRuntimeErrors) {
  std::string out;
  EXPECT_EQ(RunFgc("calibrate --experiment x.yaml --out " + P("o.yaml") + " --loss foo", &out), 2);
  EXPECT_NE(out.find("--loss"), std::string::npos) << out;
  EXPECT_EQ(RunFgc("calibrate --experiment " + P("missing.yaml") + " --out " + P("o.yaml"), &out),
            1);
  EXPECT_NE(out.find("missing.yaml"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(P("o.yaml")));
  // A case without a measurement: runtime error naming the case, no output.
  std::ofstream(P("bad.yaml")) << "format_version: 1\ncases:\n  - {name: k1, leg: LF, q_cmd_rad: "
                                  "[0, 0, 0], load: {force_N: [0, 0, 1]}}\n";
  EXPECT_EQ(RunFgc("calibrate --experiment " + P("bad.yaml") + " --out " + P("o.yaml"), &out), 1);
  EXPECT_NE(out.find("k1"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(P("o.yaml")));
  EXPECT_EQ(RunFgc("plan-experiment --cases 0 --out " + P("p.yaml"), &out), 2);
  EXPECT_NE(out.find("--cases"), std::string::npos) << out;
}

TEST_F(CalibCli, PlanExperimentWritesALoadableSkeleton) {
  std::string out;
  ASSERT_EQ(RunFgc("plan-experiment --cases 8 --grid 3 --out " + P("plan.yaml") + " --json", &out),
            0)
      << out;
  nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["cases"].size(), 8u);
  Experiment ex = util::ValueOrThrow(LoadExperiment(P("plan.yaml")));
  EXPECT_EQ(ex.cases.size(), 8u);
  for (const BenchCase& c : ex.cases) EXPECT_FALSE(c.has_measurement);
}

// plan-experiment over every parameter (issue 11): soft servos -> all nine
// fitted parameters in the JSON, the rotation sigma carried into the skeleton;
// --no-rotation reported; bad --sigma-deg / --joints are usage errors naming the flag.
TEST_F(CalibCli, PlanExperimentSoftServoPlansEveryParameter) {
  const std::string robot = std::string(FGC_TEST_DATA_DIR) + "/robots/soft_servo_example.yaml";
  std::string out;
  ASSERT_EQ(RunFgc("plan-experiment --robot " + robot + " --grid 3 --sigma-deg 0.04 --out " +
                       P("plan.yaml") + " --json",
                   &out),
            0)
      << out;
  nlohmann::json j = nlohmann::json::parse(out);
  ASSERT_TRUE(j["fitted_parameters"].is_object()) << out;
  EXPECT_EQ(j["fitted_parameters"].size(), 9u) << out;
  for (const char* name :
       {"link1.EI_x", "link2.EI_z", "link3.EI_z", "q1.stiffness", "q2.stiffness", "q3.stiffness"}) {
    ASSERT_TRUE(j["fitted_parameters"].contains(name)) << name;
    const double r = j["fitted_parameters"][name].get<double>();
    EXPECT_GT(r, 0.0) << name;
    EXPECT_LT(r, 0.05) << name;
  }
  EXPECT_TRUE(j["rotation"].get<bool>());
  for (const char* k : {"out", "candidates", "rejected", "condition_number", "singular_values",
                        "predicted_rel_std", "joint_rel_std_if_fitted", "cases"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["predicted_rel_std"].size(), 6u);
  EXPECT_EQ(j["cases"].size(), 24u);
  Experiment ex = util::ValueOrThrow(LoadExperiment(P("plan.yaml")));
  EXPECT_DOUBLE_EQ(ex.default_sigma_deg, 0.04);
  EXPECT_EQ(ex.cases.size(), 24u);

  ASSERT_EQ(RunFgc("plan-experiment --robot " + robot + " --grid 3 --no-rotation --joints fix " +
                       "--out " + P("plan2.yaml") + " --json",
                   &out),
            0)
      << out;
  j = nlohmann::json::parse(out);
  EXPECT_FALSE(j["rotation"].get<bool>());
  EXPECT_EQ(j["fitted_parameters"].size(), 6u) << out;
  EXPECT_FALSE(j["fitted_parameters"].contains("q1.stiffness"));
  // Text output: one line per fitted parameter.
  ASSERT_EQ(RunFgc("plan-experiment --robot " + robot + " --grid 3 --out " + P("plan3.yaml"), &out),
            0)
      << out;
  for (const char* name : {"link1.EI_x", "q3.stiffness"})
    EXPECT_NE(out.find(std::string(name) + ": predicted relative std"), std::string::npos) << out;

  for (const std::string bad : {"--sigma-deg -1", "--sigma-deg 0", "--joints foo"}) {
    EXPECT_EQ(
        RunFgc("plan-experiment --robot " + robot + " " + bad + " --out " + P("bad.yaml"), &out), 2)
        << bad << ": " << out;
    EXPECT_NE(out.find(bad.substr(0, bad.find(' ')) + ":"), std::string::npos)
        << bad << ": " << out;
    EXPECT_FALSE(fs::exists(P("bad.yaml"))) << bad;
  }
}

}  // namespace
}  // namespace fgc::calib
