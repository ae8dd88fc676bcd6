// `fgc calibrate` and `fgc plan-experiment` end to end through the CLI:
// contract keys of report.json, usage errors (exit 2), runtime errors
// (exit 1, no output left behind).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../cli_runner.h"
#include "calib/experiment.h"
#include "calib_test_helpers.h"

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
  std::string out;
  const std::string robot = std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml";
  ASSERT_EQ(RunFgc("calibrate --robot " + robot + " --experiment " + P("ex.yaml") + " --out " +
                       P("fit.yaml") + " --report " + P("rep") + " --truth " + robot,
                   &out),
            0)
      << out;
  model::RobotModel fitted = util::ValueOrThrow(model::LoadRobot(P("fit.yaml")));
  EXPECT_NEAR(fitted.legs[0].links[2].k_z_N_per_m / 973.5, 1.0, 0.05);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(P("rep/report.json")));
  ASSERT_TRUE(j["parameters"].is_array());
  ASSERT_EQ(j["parameters"].size(), 9u);  // 3 links x 2 directions + 3 joints
  for (const auto& p : j["parameters"]) {
    for (const char* k :
         {"name", "value", "unit", "std", "ci95_low", "ci95_high", "identifiable", "truth"})
      EXPECT_TRUE(p.contains(k)) << k;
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

}  // namespace
}  // namespace fgc::calib
